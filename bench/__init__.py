"""Benchmarks of routesearch against what a user would otherwise use (``python -m bench``).

Run from the repository root (``make bench``); each ``case_*`` module returns rows that time
routesearch and a baseline on the same work in the same run.
"""
