"""The whole stack against the simulated field in one process: determinism, the rules kept, the CLI contract."""

from __future__ import annotations

import json
import math

import pytest

from robostack.cli import main
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from sim.runner import MATCHES, InProcessMatch, MatchOptions


def play(seconds: float, seed: int) -> tuple[InProcessMatch, list[tuple[float, RefereeCommand, list[float]]]]:
    """Run a 2v2 match, recording each tick's referee command and every robot's speed."""
    match = InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=seconds, seed=seed))
    timeline = []
    for _ in range(round(seconds * 100)):
        match.step()
        truth = match.world.truth()
        timeline.append((match.world.time, match.game_controller.command, [r.speed for r in truth.robots]))
    return match, timeline


def test_the_same_seed_plays_the_same_match() -> None:
    first, one = play(6.0, seed=5)
    second, two = play(6.0, seed=5)
    try:
        assert first.world.truth() == second.world.truth()
        assert one == two
        assert first.result() == second.result()
    finally:
        first.close()
        second.close()


def test_stop_is_kept_and_the_kickoff_taken_through_the_whole_loop() -> None:
    # HALT and STOP mid-play, with robots at speed: the scenarios in tests/sim/test_stack_scenarios.py.
    match, timeline = play(12.0, seed=2)
    try:
        # The referee counts every robot closer than 0.5 m to the ball or faster than 1.5 m/s after STOP's
        # 2 s grace: the safety layer must keep that at zero, whatever the team asks for.
        assert match.result().rule_violations == {"stop_distance": 0}
        commands = [command for _, command, _ in timeline]
        assert RefereeCommand.NORMAL_START in commands  # the match got going: kickoff given and taken
        assert (
            max(max(speeds) for _, command, speeds in timeline if command is RefereeCommand.NORMAL_START)
            > 0.5
        )
    finally:
        match.close()


def test_radio_frames_go_out_every_tick_without_errors() -> None:
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=2.0, seed=1)) as match:
        result = match.run()
        assert result.radio == {"frames": 2 * 200, "errors": 0}
        assert all(station.stats.watchdog_stops == 0 for station in match.field.stations.values())
        assert math.isclose(result.sim_time_s, 2.0)
        assert set(match.pipelines) == {TeamColor.YELLOW, TeamColor.BLUE}


def test_sim_cli_json_keys(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "--match", "2v2", "--duration", "3", "--seed", "4", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert list(result) == [
        "score",
        "sim_time_s",
        "wall_time_s",
        "realtime_factor",
        "radio",
        "rule_violations",
        "watchdog_stops",
        "teams",
        "ea_share",
    ]
    assert set(result["score"]) == {"yellow", "blue"} and result["sim_time_s"] == 3.0
    assert result["teams"] == {"yellow": "baseline", "blue": "baseline"}
    assert result["ea_share"] == {"yellow": {}, "blue": {}}  # the baseline has no EAs
    assert result["radio"]["frames"] == 600 and result["radio"]["errors"] == 0
    assert result["realtime_factor"] > 0


def test_sim_cli_reports_the_order_based_teams_ea_shares(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["sim", "--duration", "3", "--seed", "4", "--yellow", "order", "--blue", "idle", "--json"]
    assert main(args) == 0
    shares = json.loads(capsys.readouterr().out)["ea_share"]
    assert shares["blue"] == {} and shares["yellow"]
    assert abs(sum(shares["yellow"].values()) - 1.0) < 1e-5


def test_sim_cli_mistakes_are_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["sim", "--match", "3v3"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "--match" in err and err.count("\n") == 1
