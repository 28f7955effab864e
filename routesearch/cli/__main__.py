"""``python -m routesearch.cli``: the command line."""

import sys

from routesearch.cli.main import main

sys.exit(main())
