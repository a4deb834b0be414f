"""Lockstep (sim/lockstep.py): the blue stack in a worker process plays the same match, byte for byte."""

from __future__ import annotations

import hashlib
import io

import pytest

from robostack.errors import ConfigError
from robostack.model.game import GameState
from robostack.model.world import TeamColor, WorldState
from robostack.radio.link import RadioLink
from robostack.radio.pair import cable_names
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team, TeamDecision
from sim.injection import FaultKind, InjectedFault
from sim.lockstep import WorkerError
from sim.runner import MATCHES, InProcessMatch, MatchOptions, MatchResult

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE


def play(options: MatchOptions, *, parallel: bool) -> tuple[MatchResult, str, dict[str, int]]:
    """The match's result, a hash of every tick (both teams' decisions, yellow's whole tick, blue's whole
    tick when the match has them, the field's truth) and what blue's base station received."""
    digest, deciding = hashlib.sha256(), 0
    teams: dict[TeamColor, Team] = {YELLOW: OrderedTeam(), BLUE: OrderedTeam()}  # EAs on both sides
    with InProcessMatch(options, teams, parallel=parallel) as match:
        assert set(match.remotes) == ({BLUE} if parallel else set())

        def observe(match: InProcessMatch) -> None:
            nonlocal deciding
            deciding += all(match.last_decisions[color] for color in (YELLOW, BLUE))
            digest.update(repr((match.last_decisions, match.field.truth)).encode())
            digest.update(repr(match.last_ticks[YELLOW]).encode())
            if options.inject:  # the fault meter reads whole ticks: the worker sends them then
                digest.update(repr(match.last_ticks[BLUE]).encode())

        result = match.run(observe=observe)
    assert deciding > 300  # both teams' robots decided in most ticks (not before the first camera frame)
    station = match.field.stations[BLUE].stats
    return (
        result,
        digest.hexdigest(),
        {"frames": station.frames_received, "commands": station.commands_dispatched},
    )


def test_the_worker_plays_the_same_match_as_one_process() -> None:
    options = MatchOptions(MATCHES["2v2"], duration_s=4.0, seed=3)
    assert play(options, parallel=True) == play(options, parallel=False)
    assert not cable_names() and not RadioLink.open_links()


def test_with_faults_the_worker_sends_whole_ticks_and_the_figures_agree() -> None:
    inject = (
        InjectedFault(FaultKind.RADIO_OUTAGE, 1.5, 0.5, team=BLUE),  # blue's stack notices, in the worker
        InjectedFault(FaultKind.HALT, 2.5),
    )
    options = MatchOptions(MATCHES["2v2"], duration_s=4.0, seed=1, inject=inject)
    parallel, in_process = play(options, parallel=True), play(options, parallel=False)
    assert parallel == in_process
    assert parallel[0].faults and any(BLUE in report.teams for report in parallel[0].faults)


@pytest.mark.parametrize(
    "radio, record", [("pty", None), ("pair", io.BytesIO())], ids=["another radio", "a recording"]
)
def test_lockstep_is_refused_where_it_cannot_be_the_same_match(radio: str, record: io.BytesIO | None) -> None:
    with pytest.raises(ConfigError, match="parallel"):
        InProcessMatch(MatchOptions(MATCHES["2v2"]), radio=radio, record=record, parallel=True)


class Failing:
    """A team whose decision fails after a few ticks, in the worker."""

    def __init__(self) -> None:
        self.ticks = 0

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        self.ticks += 1
        if self.ticks > 3:
            raise RuntimeError("the team broke on purpose")
        return TeamDecision(())


def test_a_failing_worker_is_reported_with_its_traceback_and_the_match_closes() -> None:
    teams: dict[TeamColor, Team] = {YELLOW: BaselineTeam(), BLUE: Failing()}
    match = InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=10.0, seed=1), teams, parallel=True)
    with pytest.raises(WorkerError, match="the team broke on purpose"):
        match.run()
    match.close()
    match.close()  # safe twice
    assert not match.remotes[BLUE].process.is_alive()
    assert not cable_names() and not RadioLink.open_links()


def test_close_stops_the_workers_robots_and_ends_the_worker() -> None:
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=1.0, seed=1), parallel=True) as match:
        match.run()
        remote = match.remotes[BLUE]
        sent_before = remote.frames_sent
    assert not remote.process.is_alive() and remote.process.exitcode == 0
    assert remote.frames_sent > sent_before  # the stop frames
    station = match.field.stations[BLUE]
    assert station.stats.frames_received == remote.frames_sent  # every one reached the base station
