"""Figures, one module per family (matplotlib imported inside each function, Agg backend).

``style`` (colours, checks, reproducible saving), ``bodies`` (Fig. 1), ``traces`` (Fig. 2),
``profiles``, ``heatmaps``, ``graphs``, ``animation`` (GIF/MP4), ``overview`` (what
``routesearch plot`` draws) and ``viewer3d`` (the interactive page).
"""
