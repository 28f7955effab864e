"""The study of the paper: its printed data read critically, the audit, tables, report, figures.

The top library layer: it may import every layer below it, and nothing imports it but the CLI.
Its public names are imported lazily (matplotlib only when a report is built).

Examples
--------
>>> from routesearch.study import verify_table1
>>> verify_table1().ok
True
"""

from __future__ import annotations

import importlib

# public name -> defining module
_EXPORTS = {
    "paper_vertices": "paper",
    "verify_table1": "paper",
    "Claim": "audit",
    "audit_claims": "audit",
    "audit_text": "audit",
    "twelve_readings": "readings",
    "build_report": "report.build",
    "ReportBuild": "report.build",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'routesearch.study' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # cache: later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
