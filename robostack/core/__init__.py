"""The paper as a library: elementary actions, Algorithm 1, plans (Fig. 3) and Theorem 1's analysis.

Domain-free and reusable for any robot: this package imports nothing else of robostack. docs/theory.md maps
every symbol of the paper to the function that computes it.

The names below load on first use (PEP 562): importing the error root (``robostack.errors`` imports
``robostack.core.errors``, which runs this file) must not import numpy with Algorithm 1, so that a light
command (``robostack radio ...``) pays only for what it uses.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from robostack.core.errors import ConfigError, NoAdmissibleActionError, RobostackError

if TYPE_CHECKING:
    from robostack.core.action import ElementaryAction
    from robostack.core.plans import CheckResult, PlanSet, Violation, check, enumerate_merges, merge
    from robostack.core.policy import MISSION, Decision, OrderedPolicy, highest_admissible
    from robostack.core.symbols import Symbol, symbol_sequence

# name -> the submodule that defines it
_LAZY = {
    "ElementaryAction": "action",
    "CheckResult": "plans",
    "PlanSet": "plans",
    "Violation": "plans",
    "check": "plans",
    "enumerate_merges": "plans",
    "merge": "plans",
    "MISSION": "policy",
    "Decision": "policy",
    "OrderedPolicy": "policy",
    "highest_admissible": "policy",
    "Symbol": "symbols",
    "symbol_sequence": "symbols",
}

__all__ = [
    "MISSION",
    "CheckResult",
    "ConfigError",
    "Decision",
    "ElementaryAction",
    "NoAdmissibleActionError",
    "OrderedPolicy",
    "PlanSet",
    "RobostackError",
    "Symbol",
    "Violation",
    "check",
    "enumerate_merges",
    "highest_admissible",
    "merge",
    "symbol_sequence",
]


def __getattr__(name: str) -> object:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value  # once loaded, a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
