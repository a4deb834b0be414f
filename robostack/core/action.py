"""The elementary action (EA): the paper's 5-tuple ``(f, φ, ψ, p̂, Θ)``.

An EA is a control law together with what it needs (precondition φ), what it promises (postcondition ψ), how
surely it delivers (p̂, the minimum probability that, started where φ holds, the state reaches ψ within Θ while
φ keeps holding) and how long that nominally takes (Θ). The core is generic over the state type ``S`` and the
command type ``C``; it never looks inside either.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from robostack.core.errors import shown

S = TypeVar("S")
C = TypeVar("C")


@dataclass(frozen=True, eq=False)
class ElementaryAction(Generic[S, C]):
    """One EA. Equality is identity: two EAs with the same name belong to different policies.

    Attributes:
        name: unique within a policy; orderings and plan files refer to EAs by name.
        control_law: f, state -> command.
        precondition: φ, state -> is this EA admissible?
        postcondition: ψ, state -> has the nominal result been reached?
        p_min: p̂ in (0, 1].
        nominal_duration: Θ in seconds, > 0.
    """

    name: str
    control_law: Callable[[S], C]
    precondition: Callable[[S], bool]
    postcondition: Callable[[S], bool]
    p_min: float
    nominal_duration: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"elementary action name: expected a non-empty string, got {self.name!r}")
        check_probability(self.p_min, f"{self.name}.p_min")
        check_duration(self.nominal_duration, f"{self.name}.nominal_duration")
        for field in ("control_law", "precondition", "postcondition"):
            if not callable(getattr(self, field)):
                raise TypeError(f"{self.name}.{field}: expected a callable, got {getattr(self, field)!r}")

    def __repr__(self) -> str:
        return (
            f"ElementaryAction({self.name!r}, p_min={self.p_min}, nominal_duration={self.nominal_duration})"
        )


def check_probability(value: object, what: str) -> float:
    """Return ``value`` as a float if it is a p̂ in (0, 1]; raise ``ValueError`` naming ``what`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 < value <= 1.0:
        raise ValueError(f"{what}: expected a probability in (0, 1], got {shown(value)}")
    return float(value)


def check_duration(value: object, what: str) -> float:
    """Return ``value`` as a float if it is a finite duration > 0; raise ``ValueError`` otherwise."""
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or not value > 0.0
    ):
        raise ValueError(f"{what}: expected a finite duration > 0 s, got {shown(value)}")
    return float(value)


def unique_names(names: list[str], what: str) -> None:
    """Raise ``ValueError`` naming the first repeated name."""
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{what}: expected unique names, {name!r} appears twice")
        seen.add(name)
