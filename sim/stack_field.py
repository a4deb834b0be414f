"""The whole stack as a scenario field: the in-process match, with the truth from the physics.

A :class:`StackField` is what :func:`sim.scenario.run` steps when a scenario judges the stack rather than the
physics: both teams' pipelines decide on real SSL-Vision and Referee packets and drive their robots over the
radio, exactly as in ``robostack sim``; the scenario only watches, and plays the human operator of the game
controller (:meth:`StackField.call`). Its observations carry the game controller's calls as events and a
:class:`~sim.scenario.MatchView`: the referee's command, stage and score, and the phase each stack's game-state
machine has made of the packets — nothing of the teams' insides, so the same scenario runs against any
:class:`~robostack.soccer.team.Team`.

Faults (``sim.injection``) are part of the match's options: ``StackField.two_v_two(seed, faults=[...])`` plays
them at their times; a scenario's trigger may add one as it goes (:meth:`StackField.inject`); and
:meth:`StackField.fault_reports` measures them so far, as ``robostack sim --fault`` does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Mapping

from robostack.model.rules import Division
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from robostack.resources import Resource
from robostack.soccer.team import Team
from sim.errors import NotReachedError
from sim.fault_report import FaultReport
from sim.injection import InjectedFault
from sim.runner import InProcessMatch, MatchKind, MatchOptions
from sim.scenario import Happening, MatchView
from sim.truth import Truth
from sim.world import SimWorld


class StackField(Resource):
    """An :class:`~sim.runner.InProcessMatch` seen as a :class:`~sim.scenario.Field`; a context manager.

    ``step_to`` runs whole control ticks (10 ms at the default 100 Hz), so a scenario's check rate should be the
    control rate or a divisor of it.
    """

    def __init__(self, options: MatchOptions, teams: Mapping[TeamColor, Team] | None = None) -> None:
        self.match = InProcessMatch(options, dict(teams) if teams is not None else None)

    @classmethod
    def two_v_two(
        cls,
        seed: int,
        teams: Mapping[TeamColor, Team] | None = None,
        *,
        faults: Iterable[InjectedFault] = (),
        camera: str = "realistic",
    ) -> StackField:
        """The 2v2 Division B match the scenarios use: halves long enough that no scenario meets the clock;
        ``camera`` names the camera profile (``sim.camera.PROFILES``)."""
        return cls.division_b(2, seed, teams, faults=faults, camera=camera)

    @classmethod
    def division_b(
        cls,
        robots: int,
        seed: int,
        teams: Mapping[TeamColor, Team] | None = None,
        *,
        faults: Iterable[InjectedFault] = (),
        camera: str = "realistic",
    ) -> StackField:
        """A Division B match of ``robots`` a side (a keeper and field players) with the 2v2's long halves: a
        3v3 has two field players, for a pass; ``faults`` are injected at their times."""
        options = MatchOptions(MatchKind(Division.B, robots), duration_s=120.0, seed=seed, camera=camera)
        return cls(dataclasses.replace(options, inject=tuple(faults)), teams)

    def inject(self, fault: InjectedFault) -> None:
        """One more fault, from now on (a scenario's trigger): ``InProcessMatch.inject``."""
        self.match.inject(fault)

    def fault_reports(self) -> tuple[FaultReport, ...]:
        """The injected faults measured on the match so far (``MatchResult.faults``)."""
        return self.match.result().faults

    @property
    def world(self) -> SimWorld:
        """The physics, for a setup or trigger that moves the ball as a referee or a test would."""
        return self.match.world

    @property
    def time(self) -> float:
        return self.match.time

    def step_to(self, t: float) -> None:
        """Play control ticks until sim time ``t`` (never backwards; ``t`` between ticks rounds up)."""
        while self.match.time < t - 1e-9:
            self.match.step()

    def truth(self) -> Truth:
        return self.match.world.truth()

    def pop_events(self) -> list[Happening]:
        """The world's events (the game controller drains and hands them on) and its calls, by time."""
        gc = self.match.game_controller
        happened: list[Happening] = [*gc.pop_events(), *gc.pop_calls()]
        return sorted(happened, key=lambda happening: happening.time)

    def match_view(self) -> MatchView:
        gc, now = self.match.game_controller, self.match.time
        phases = {color: pipeline.game.state(now).phase for color, pipeline in self.match.pipelines.items()}
        sides = gc.config.blue_team_on_positive_half
        return MatchView(gc.command, gc.command_time, gc.stage, gc.score, phases, sides)

    def call(
        self, command: RefereeCommand, at: float | None = None, *, target: tuple[float, float] | None = None
    ) -> None:
        """The operator gives ``command`` at sim time ``at`` (default: the next tick), a BALL_PLACEMENT with its
        ``target``; see ``GameController.inject``."""
        self.match.game_controller.inject(command, self.time if at is None else at, target=target)

    def play_until(self, done: Callable[[MatchView], bool], timeout: float) -> None:
        """Play (a scenario's setup) until ``done`` holds of the match, or raise
        :class:`~sim.errors.NotReachedError` after ``timeout`` s."""
        end = self.time + timeout
        while not done(self.match_view()):
            if self.time >= end - 1e-9:
                raise NotReachedError(f"the match did not get there in {timeout} s (at {self.match_view()})")
            self.match.step()

    def _release(self) -> None:
        self.match.close()
