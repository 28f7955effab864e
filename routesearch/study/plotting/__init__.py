"""Figures (matplotlib, imported inside each function so the rest of routesearch never needs it)."""
