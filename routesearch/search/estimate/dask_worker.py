"""Set-up of the worker processes of a local Dask cluster (a Dask preload module).

A local cluster's workers share the terminal's process group, so Ctrl-C reaches them too. The
estimate's own process takes the interrupt, says it in one line and closes the cluster; a
worker that died of it first left the scheduler (in that process) reporting the lost worker's
tasks besides that line. So the workers ignore SIGINT from the moment they are set up.
"""

from __future__ import annotations

import signal

__all__ = ["dask_setup"]


def dask_setup(worker) -> None:
    """Called by Dask in each worker process as it starts: ignore Ctrl-C there."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
