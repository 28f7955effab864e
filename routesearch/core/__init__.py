"""Core geometry: quaternion algebra, the polytopes and other orientation sources, metrics.

The bottom layer of routesearch: it imports nothing from the other layers.
"""
