"""Scripted test doubles: EAs whose conditions are read off the state instead of computed.

The state of a scripted EA is a ``Row``: the admissibility flags of one robot (lowest priority first) and its
postcondition flags. Tests build tiny policies from these, with no mocks (as py_trees' tests do).
"""

from __future__ import annotations

from dataclasses import dataclass

from robostack.core import ElementaryAction, OrderedPolicy


@dataclass(frozen=True)
class Row:
    admissible: tuple[bool, ...]
    done: tuple[bool, ...] = ()
    mission: bool = False


def scripted(index: int, name: str | None = None, p_min: float = 0.9, theta: float = 1.0):
    """EA number ``index``: admissible when ``row.admissible[index]``; its command is its own name."""
    label = name or f"ea{index}"
    return ElementaryAction(
        label,
        control_law=lambda row: label,
        precondition=lambda row: row.admissible[index],
        postcondition=lambda row: bool(row.done and row.done[index]),
        p_min=p_min,
        nominal_duration=theta,
    )


def scripted_policy(size: int) -> OrderedPolicy[Row, str]:
    return OrderedPolicy([scripted(i) for i in range(size)], mission=lambda row: row.mission)
