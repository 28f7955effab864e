"""The estimation methods by name, and how ``method="auto"`` chooses among them.

Each method is a :class:`~.batches.Method` of its subpackage (:mod:`.frontier.method`,
:mod:`.smc.method`); to add one, write its ``prepare`` and list it in :data:`REGISTRY`.
"""

from __future__ import annotations

from dataclasses import replace

from routesearch.errors import InvalidInputError
from routesearch.search.estimate.batches import DoesNotFit, Method, Prepared, Request
from routesearch.search.estimate.frontier.method import FRONTIER
from routesearch.search.estimate.smc.method import SMC
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["AUTO_FRONTIER_DEGREE", "REGISTRY", "choose", "prepare"]

#: The methods ``method=`` names (``"auto"`` chooses among them).
REGISTRY: dict[str, Method] = {m.name: m for m in (SMC, FRONTIER)}
#: ``method="auto"`` takes the frontier method on graphs of at most this degree (the 120-cell's
#: is 4: there growing routes die and the smc estimate is far too low), smc above (the
#: 600-cell's is 12: smc reaches ±1 % in 10 s, the frontier method ±10 %).
AUTO_FRONTIER_DEGREE = 6


def choose(target: HamiltonTarget, method: str) -> str:
    """The method ``method`` names, or for ``"auto"`` the one the rule by degree picks.

    Examples
    --------
    >>> import numpy as np
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> choose(hamilton_target(np.ones((9, 9), dtype=bool) & ~np.eye(9, dtype=bool)), "auto")
    'smc'
    """
    if method != "auto":
        return method
    sparse = target.n > 0 and int(target.degrees.max()) <= AUTO_FRONTIER_DEGREE
    return "frontier" if sparse else "smc"


def prepare(request: Request) -> Prepared:
    """The batches of the chosen method; under ``"auto"``, smc when the frontier method does
    not fit (its ``note`` says why). A method asked for by name that does not fit is refused."""
    auto = request.options.method == "auto"
    name = choose(request.target, request.options.method)
    try:
        return REGISTRY[name].prepare(replace(request, fallback=auto and name != "smc"))
    except DoesNotFit as why:
        if not auto:
            raise InvalidInputError(why.message, param=why.param) from None
        return replace(SMC.prepare(request), note=why.note)
