"""Files: route files and their schema, orientation files, sample and listing files, safe output.

Imports :mod:`routesearch.core`, :mod:`routesearch.search` and :mod:`routesearch.motion`.
"""
