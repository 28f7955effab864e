"""The command line: a thin layer over the Python API, one module per subcommand."""

from routesearch.cli.main import main

__all__ = ["main"]
