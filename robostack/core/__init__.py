"""The paper as a library: elementary actions, Algorithm 1, plans (Fig. 3) and Theorem 1's analysis.

Domain-free and reusable for any robot: this package imports nothing else of robostack. docs/theory.md maps
every symbol of the paper to the function that computes it.
"""

from robostack.core.action import ElementaryAction
from robostack.core.errors import ConfigError, NoAdmissibleActionError, RobostackError
from robostack.core.plans import CheckResult, PlanSet, Violation, check, enumerate_merges, merge
from robostack.core.policy import MISSION, Decision, OrderedPolicy, highest_admissible
from robostack.core.symbols import Symbol, symbol_sequence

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
