"""Roles and their assignment: each tick every field robot gets one role of the play, by an optimal assignment
on a cost matrix (``scipy.optimize.linear_sum_assignment``, the Jonker–Volgenant solver), as STP teams do.

A role's cost for a robot is the time it needs to reach the role's target (m over the drive's top speed, or
the role's own estimate, e.g. the time to meet a rolling ball), less ``hysteresis`` seconds for the role the
robot held last tick: a role changes hands only when another robot is clearly better placed, so roles do not
flap between two robots standing at almost the same distance.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from robostack.model.command import Command
from robostack.model.world import Robot
from robostack.soccer.baseline.geometry import Point


@dataclass(frozen=True)
class Role:
    """One job of a play.

    Attributes:
        name: unique within the play (``attacker``, ``support_1``, ``defender_2``...); the hysteresis keys on it.
        target: where the job is, our frame (m): the cost is the time to get there.
        act: the skill or tactic that drives the robot holding the role this tick.
        exempt: the role may approach the ball at our set piece (the kicker, the placer).
        cost: the time (s) a robot needs for the job, when it is not just the way to ``target``.
    """

    name: str
    target: Point
    act: Callable[[Robot], Command]
    exempt: bool = False
    cost: Callable[[Robot], float] | None = None


def assign(
    robots: Sequence[Robot],
    roles: Sequence[Role],
    previous: Mapping[int, str],
    *,
    speed: float,
    hysteresis: float,
) -> dict[int, Role]:
    """Robot id → role, minimising the summed cost. With fewer robots than roles the first roles (the play's
    priorities) are filled; every robot gets a role when there are enough. Ties break by robot id and role
    order (the solver is deterministic), so the same inputs give the same assignment."""
    ordered = sorted(robots, key=lambda robot: robot.id)
    wanted = list(roles[: len(ordered)])
    if not ordered or not wanted:
        return {}
    if len(ordered) == 1:  # one robot, one role: the only assignment, without the costs and the solver
        return {ordered[0].id: wanted[0]}
    table = []  # rows of Python floats, one array at the end (a numpy item write per cell costs more)
    for robot in ordered:
        held = previous.get(robot.id)
        row = []
        for role in wanted:
            if role.cost is not None:
                value = role.cost(robot)
            else:
                value = math.hypot(role.target[0] - robot.x, role.target[1] - robot.y) / speed
            if held == role.name:
                value -= hysteresis
            row.append(value)
        table.append(row)
    # Imported here: scipy.optimize costs ≈ 0.28 s to import, half of every `robostack sim` start-up (and of
    # `--help`); after the first call this is a dictionary lookup.
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(np.array(table, dtype=float))
    return {ordered[int(i)].id: wanted[int(j)] for i, j in zip(rows, cols, strict=True)}
