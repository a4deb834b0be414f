"""The order-based policy: Algorithm 1 of the paper.

A policy is nothing but an ordering of EAs, written as in the paper **lowest priority first**. At every tick the
EA with the highest index whose precondition φ holds is applied (the paper's eq. 3); the run ends when the
mission φ* holds. The ordering never reads the state itself; only the preconditions do.

Two paths compute the same choice:

* ``OrderedPolicy.decide(state)`` evaluates every precondition of one state and returns a ``Decision``
  (which EAs were admissible, which one is active, whether its ψ holds), the record the analysis tools need;
* ``highest_admissible(matrix, mission)`` takes a boolean admissibility matrix (robots × EAs) that the caller
  filled, and picks for all robots at once with numpy. A property test proves both paths equal.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt

from robostack.core.action import ElementaryAction, unique_names
from robostack.core.errors import NoAdmissibleActionError

S = TypeVar("S")
C = TypeVar("C")

MISSION = -1
"""``active_index`` of a decision (and entry of ``highest_admissible``) when the mission holds."""


@dataclass(frozen=True)
class Decision:
    """What Algorithm 1 decided for one state.

    Attributes:
        active: name of the EA applied, ``None`` when the mission holds (nothing is applied).
        active_index: its position in the ordering (0 = lowest priority), ``MISSION`` (-1) when the mission holds.
        admissible: names of every EA whose φ holds, lowest priority first; empty when the mission holds
            (Algorithm 1 stops there and evaluates no precondition).
        postcondition: ψ of the active EA in this state; ``None`` when the mission holds.
        mission: whether φ* holds.
    """

    active: str | None
    active_index: int
    admissible: tuple[str, ...]
    postcondition: bool | None
    mission: bool


class OrderedPolicy(Generic[S, C]):
    """An ordering of EAs, lowest priority first, and the mission predicate φ*.

    Args:
        actions: the EAs in increasing priority; the last admissible one wins.
        mission: φ*, state -> has the mission been accomplished?
        name: used in error messages only.
    """

    def __init__(
        self,
        actions: Sequence[ElementaryAction[S, C]],
        mission: Callable[[S], bool],
        *,
        name: str = "policy",
    ) -> None:
        if not actions:
            raise ValueError(f"{name}: expected at least one elementary action")
        unique_names([action.name for action in actions], f"{name} ordering")
        if not callable(mission):
            raise TypeError(f"{name}: mission must be a callable, got {mission!r}")
        self.actions: tuple[ElementaryAction[S, C], ...] = tuple(actions)
        self.mission = mission
        self.name = name
        self._index = {action.name: position for position, action in enumerate(self.actions)}

    @classmethod
    def from_ordering(
        cls,
        available: Mapping[str, ElementaryAction[S, C]] | Iterable[ElementaryAction[S, C]],
        order: Sequence[str],
        mission: Callable[[S], bool],
        *,
        name: str = "policy",
    ) -> OrderedPolicy[S, C]:
        """Build a policy from an ordering of names (lowest first), e.g. one read from a TOML file."""
        by_name = dict(available) if isinstance(available, Mapping) else {a.name: a for a in available}
        unknown = [item for item in order if item not in by_name]
        if unknown:
            raise ValueError(f"{name}: unknown elementary actions {unknown}; known: {sorted(by_name)}")
        return cls([by_name[item] for item in order], mission, name=name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(action.name for action in self.actions)

    def action(self, name: str) -> ElementaryAction[S, C] | None:
        """The EA of this ordering called ``name``, or ``None``."""
        position = self._index.get(name)
        return None if position is None else self.actions[position]

    def index(self, name: str) -> int:
        """Position of the EA called ``name`` in the ordering (0 = lowest priority)."""
        return self._index[name]

    def __len__(self) -> int:
        return len(self.actions)

    def admissibility(self, state: S) -> list[bool]:
        """φ_i(state) for every EA, lowest priority first."""
        return [bool(action.precondition(state)) for action in self.actions]

    def decide(self, state: S) -> Decision:
        """Algorithm 1 for one state: the highest admissible EA, or the mission flag.

        Raises:
            NoAdmissibleActionError: the mission does not hold and no precondition does either.
        """
        if self.mission(state):
            return Decision(None, MISSION, (), None, True)
        admissible = self.admissibility(state)
        active = highest_true(admissible)
        if active is None:
            raise NoAdmissibleActionError(
                f"{self.name}: the mission does not hold and none of {list(self.names)} is admissible"
            )
        action = self.actions[active]
        return Decision(
            active=action.name,
            active_index=active,
            admissible=tuple(a.name for a, ok in zip(self.actions, admissible, strict=True) if ok),
            postcondition=bool(action.postcondition(state)),
            mission=False,
        )

    def act(self, state: S) -> tuple[Decision, C | None]:
        """Decide, then apply the active EA's control law f; the command is ``None`` when the mission holds."""
        decision = self.decide(state)
        if decision.active is None:
            return decision, None
        return decision, self.actions[decision.active_index].control_law(state)

    def admissibility_rows(self, states: Sequence[S]) -> list[list[bool]]:
        """φ_i(state_r) for every state (one list a state) and EA (lowest priority first), as Python lists."""
        preconditions = [action.precondition for action in self.actions]
        return [[bool(phi(state)) for phi in preconditions] for state in states]

    def admissibility_matrix(self, states: Sequence[S]) -> npt.NDArray[np.bool_]:
        """φ_i(state_r) for every state (rows) and EA (columns, lowest priority first)."""
        rows = self.admissibility_rows(states)
        return np.array(rows, dtype=np.bool_).reshape(len(states), len(self.actions))


def highest_admissible(
    admissible: npt.ArrayLike, mission: npt.ArrayLike | None = None
) -> npt.NDArray[np.intp]:
    """Algorithm 1 for many robots at once: the highest admissible column of each row.

    Args:
        admissible: boolean matrix, one row a robot, one column an EA in the ordering (lowest priority first).
        mission: optional boolean vector, one entry a robot; where it holds the result is ``MISSION``.

    Returns:
        The active EA's column for every row, ``MISSION`` (-1) where the mission holds.

    Raises:
        NoAdmissibleActionError: some row has neither its mission nor any admissible EA; names those rows.
        ValueError: the shapes do not fit.
    """
    matrix = np.asarray(admissible, dtype=np.bool_)  # no copy when it is a boolean array already
    if matrix.ndim != 2 or matrix.shape[1] == 0:
        raise ValueError(
            f"admissible: expected a (robots, actions) matrix with actions > 0, got {matrix.shape}"
        )
    rows, columns = matrix.shape
    # The per-call cost is numpy's overhead per operation (11 x 9 is tiny), so each step is the cheapest found
    # (docs/decisions.md, "The arbitration's speed"): one reduction, a count instead of a second reduction.
    answered = matrix.any(axis=1)
    done: npt.NDArray[np.bool_] | None = None
    if mission is not None:
        done = np.asarray(mission, dtype=np.bool_)
        if done.shape != (rows,):
            raise ValueError(f"mission: expected a vector of {rows} entries, got shape {done.shape}")
        answered |= done
    if np.count_nonzero(answered) != rows:
        raise NoAdmissibleActionError(
            f"rows {np.flatnonzero(~answered).tolist()}: the mission does not hold and no action is admissible"
        )
    # argmax finds the first True; on the reversed columns that is the highest-priority admissible EA, whose
    # index the descending column numbers give (a lookup, cheaper than columns - 1 - argmax).
    active: npt.NDArray[np.intp] = _descending(columns)[matrix[:, ::-1].argmax(axis=1)]
    if done is not None:
        active[done] = MISSION
    return active


@functools.lru_cache(maxsize=64)
def _descending(columns: int) -> npt.NDArray[np.intp]:
    """``columns - 1, ..., 1, 0``, read-only: shared between calls, indexing it makes a new array."""
    numbers = np.arange(columns - 1, -1, -1, dtype=np.intp)
    numbers.flags.writeable = False
    return numbers


def highest_true(flags: Sequence[bool]) -> int | None:
    """Algorithm 1's pick for one robot: the highest admissible column of one row of φ's (lowest priority
    first), ``None`` when none holds. :func:`highest_admissible` is the same for a whole matrix at once."""
    for position in range(len(flags) - 1, -1, -1):
        if flags[position]:
            return position
    return None
