"""Motion of a rigid body along a route: sign choice, limits, non-stop paths and their timing."""
