"""The claim record of the audit: :class:`Claim` and its :data:`VERDICTS`."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from routesearch.core.angles import symbolic_angle

__all__ = ["VERDICTS", "Claim", "angle_symbol"]

VERDICTS = ("holds", "does not hold", "misprint")


@dataclass
class Claim:
    """One numeric claim of the paper and what the computation says about it."""

    id: str
    claim: str
    quote: str
    paper_value: object
    computed: object
    verdict: str
    explanation: str
    numbers: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return asdict(self)


def angle_symbol(x: float) -> str:
    """An angle as a symbol such as ``"2π/3"``, else 9 significant digits."""
    return symbolic_angle(float(x), max_denominator=60, tol=1e-8) or f"{float(x):.9g}"
