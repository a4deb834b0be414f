"""Tournaments: teams by name, the games' schedule and sides, the counts of a game, the statistics, the CLI."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import pytest

from robostack.cli import main
from robostack.errors import ConfigError
from robostack.model.game import GameState
from robostack.model.world import FieldGeometry, TeamColor, WorldState
from robostack.soccer.simple_teams import IdleTeam
from robostack.soccer.team import RobotDecision, TeamDecision
from sim.events import BallOut, Event, Goal, GoalSide, Kick, OutLine, Touch
from sim.game_stats import GameStats, is_shot
from sim.teams import TEAMS, Registered, TeamSpec, described, parse_team
from sim.tournament import mean_ci95, play, schedule, summarise
from sim.truth import BallTruth

Y, B = TeamColor.YELLOW, TeamColor.BLUE
GEOMETRY = FieldGeometry.division_b()  # 9 m x 6 m, goal 1 m wide

# -- the registry ---------------------------------------------------------------------------------------


def test_a_team_is_made_fresh_by_name() -> None:
    spec = parse_team("idle")
    assert spec == TeamSpec("idle") and str(spec) == "idle"
    first, second = spec.make(Y, 0), spec.make(Y, 0)
    assert isinstance(first, IdleTeam) and first is not second


def test_an_unknown_team_names_the_teams_there_are() -> None:
    with pytest.raises(ConfigError) as error:
        parse_team("nosuch", "--home")
    message = str(error.value)
    assert "--home" in message and "nosuch" in message
    assert all(name in message for name in TEAMS)
    for name, entry in TEAMS.items():
        shown = f"{name}[:{entry.arg}]" if entry.arg else name
        assert f"{shown} ({entry.help})" in described()


def test_a_team_without_an_argument_refuses_one(monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(ConfigError, match="takes none"):
        parse_team("idle:x.toml")
    monkeypatch.setitem(TEAMS, "withfile", Registered(lambda arg, color, seed: IdleTeam(), "test", "FILE"))
    assert parse_team("withfile:a.toml") == TeamSpec("withfile", "a.toml")
    assert parse_team("withfile") == TeamSpec("withfile")
    with pytest.raises(ConfigError, match="withfile:FILE"):
        parse_team("withfile:")


def test_random_teams_are_seeded_per_game_and_colour() -> None:
    spec = parse_team("random")
    draws = {
        (color, seed): spec.make(color, seed)._rng.random()  # type: ignore[attr-defined]
        for color in (Y, B)
        for seed in (0, 1)
    }
    assert len(set(draws.values())) == 4
    assert spec.make(Y, 1)._rng.random() == draws[(Y, 1)]  # type: ignore[attr-defined]


# -- the counts of one game -----------------------------------------------------------------------------


def ball(x: float, y: float, vx: float, vy: float) -> BallTruth:
    return BallTruth(x, y, 0.0, vx, vy, 0.0)


def test_a_shot_is_a_kick_towards_the_goal_the_kicker_attacks() -> None:
    # Blue defends +x, so yellow attacks +x and blue attacks -x.
    assert is_shot(Y, ball(3.0, 0.0, 4.0, 0.3), GEOMETRY, blue_on_positive_half=True)  # in at y = 0.11
    assert is_shot(Y, ball(3.0, 0.0, 4.0, 1.6), GEOMETRY, True)  # at y = 0.6, wide by 0.1 m: a near miss
    assert not is_shot(Y, ball(3.0, 0.0, 4.0, 4.0), GEOMETRY, True)  # at y = 1.5: towards the corner
    assert not is_shot(Y, ball(3.0, 0.0, -4.0, 0.0), GEOMETRY, True)  # back towards its own goal
    assert is_shot(B, ball(-3.0, 0.0, -4.0, 0.0), GEOMETRY, True)
    assert is_shot(Y, ball(-3.0, 0.0, -4.0, 0.0), GEOMETRY, blue_on_positive_half=False)


def test_passes_completed_from_a_hand_made_event_list() -> None:
    stats = GameStats(GEOMETRY)
    up = ball(0.0, 0.0, 0.0, 3.0)  # across the field: no shot
    ticks: list[list[Event]] = [
        [Kick(1.0, Y, 1, 3.0, False), Touch(1.01, Y, 1)],  # the kicker's own contact at the kick: ignored
        [Touch(1.5, Y, 2)],  # a teammate takes it: completed
        [Kick(2.0, Y, 2, 3.0, False)],
        [Touch(2.4, B, 1)],  # intercepted: not completed
        [Kick(3.0, B, 1, 3.0, False)],
        [Touch(3.5, B, 1)],  # the kicker again, later: the pass failed
        [Touch(3.6, B, 0)],
        [Kick(4.0, B, 0, 3.0, False)],
        [BallOut(4.3, 0.0, 3.0, OutLine.TOUCH_LINE, B, 0)],  # the ball left the field: over
        [Touch(5.0, B, 1)],
        [Kick(6.0, Y, 1, 3.0, False)],
        [Kick(6.2, Y, 2, 3.0, False)],  # a one-touch pass is completed by the teammate's kick
        [Goal(6.5, GoalSide.POSITIVE_X, Y, 2, 4.5, 0.0)],
        [Touch(7.0, Y, 1)],
    ]
    for events in ticks:
        stats.feed(events, up, None)
    assert stats.passes == {Y: 2}
    assert stats.kicks == {Y: 4, B: 2}
    assert stats.shots == {}


def test_shots_count_the_ball_at_the_end_of_the_kick_tick() -> None:
    stats = GameStats(GEOMETRY, blue_on_positive_half=True)
    stats.feed([Kick(1.0, Y, 1, 5.0, False)], ball(2.0, 0.2, 5.0, 0.0), None)
    stats.feed([Kick(2.0, B, 1, 5.0, False)], ball(2.0, 0.2, 5.0, 0.0), None)  # blue kicks towards its own
    stats.feed([Kick(3.0, B, 1, 5.0, False)], None, None)  # the ball not seen: not a shot
    assert stats.shots == {Y: 1}


def test_possession_is_the_share_of_ticks_with_a_known_last_touch() -> None:
    stats = GameStats(GEOMETRY, dt=0.01)
    for last in [None] * 5 + [(Y, 1)] * 3 + [(B, 0)] * 1:
        stats.feed([], None, last)
    assert stats.possession(Y) == pytest.approx(0.75) and stats.possession(B) == pytest.approx(0.25)
    assert GameStats(GEOMETRY).possession(Y) == 0.0


def deciding(*active: str | None) -> tuple[RobotDecision, ...]:
    return tuple(
        RobotDecision(number, (), name, 0.0, None if name is None else False, name is None)
        for number, name in enumerate(active)
    )


def test_ea_time_comes_from_the_decisions() -> None:
    stats = GameStats(GEOMETRY, dt=0.01)
    stats.feed([], None, None, {Y: deciding("shoot", "defense"), B: ()})
    stats.feed([], None, None, {Y: deciding("shoot", None)})
    assert stats.ea_time_s[Y] == pytest.approx({"shoot": 0.02, "defense": 0.01, "(none)": 0.01})
    assert not stats.ea_time_s[B]  # a team without EAs has no share


# -- statistics -----------------------------------------------------------------------------------------


def test_the_confidence_interval_on_known_numbers() -> None:
    # 1..5: mean 3, s = sqrt(2.5), sem = sqrt(0.5); t(0.975, 4) = 2.776445 (tables).
    mean, (low, high) = mean_ci95([1.0, 2.0, 3.0, 4.0, 5.0])
    half = 2.776445 * math.sqrt(0.5)
    assert mean == 3.0
    assert low == pytest.approx(3.0 - half, abs=1e-5) and high == pytest.approx(3.0 + half, abs=1e-5)
    assert mean_ci95([2.0, 2.0, 2.0]) == (2.0, (2.0, 2.0))
    assert mean_ci95([1.0]) == (1.0, (None, None))


# -- sides and the whole tournament ---------------------------------------------------------------------


class ColourProbe:
    """Remembers the colour the game controller told it it plays, then stands still."""

    seen: list[set[TeamColor]] = []  # noqa: RUF012 - one list per test, reset there

    def __init__(self) -> None:
        self.colors: set[TeamColor] = set()
        ColourProbe.seen.append(self.colors)

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        if game.our_color is not None:
            self.colors.add(game.our_color)
        return IdleTeam().decide(world, game)


def test_home_plays_yellow_then_blue(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(TEAMS, "probe", Registered(lambda arg, color, seed: ColourProbe(), "test"))
    home, away = parse_team("probe"), parse_team("idle")
    ColourProbe.seen = []  # parse_team made one probe to check the spec; only the games' count
    specs = schedule(home, away, match="2v2", games=3, duration_s=1.0, seed=7)
    assert [spec.seed for spec in specs] == [7, 8, 9]
    records = play(specs, jobs=1)
    assert [record.home_color for record in records] == ["yellow", "blue", "yellow"]
    assert ColourProbe.seen == [{Y}, {B}, {Y}]


def test_summary_from_home_view() -> None:
    from sim.tournament import GameRecord

    def record(index: int, home: int, away: int) -> GameRecord:
        no = {"stop_distance": 0}
        return GameRecord(
            index,
            index,
            "yellow",
            (home, away),
            (1, 0),
            (0, 1),
            (6.0, 4.0 - 2.0 * index),
            (no, no),
            ({"a": 1.0}, {}),
            10.0,
        )

    summary = summarise([record(0, 2, 0), record(1, 1, 1), record(2, 0, 1)])
    assert (summary["wins"], summary["draws"], summary["losses"]) == (1, 1, 1)
    assert summary["goals"] == {"home": 3, "away": 2}
    assert summary["goal_diff_mean"] == pytest.approx(1 / 3, abs=1e-6)
    assert summary["shots"] == {"home": 3, "away": 0} and summary["passes"] == {"home": 0, "away": 3}
    assert summary["possession"] == {"home": 0.75, "away": 0.25}  # 18 s of 24 s, not the mean of the shares
    assert summary["ea_share"] == {"a": 1.0} and summary["ea_share_away"] == {}


KEYS = {
    "games",
    "goals",
    "wins",
    "draws",
    "losses",
    "goal_diff_mean",
    "goal_diff_ci95",
    "ea_share",
    "violations",
}
ARGS = ["tournament", "--home", "baseline", "--away", "random", "--games", "2", "--duration", "8", "--json"]


def run_json(capsys: pytest.CaptureFixture[str], *extra: str) -> dict[str, Any]:
    assert main([*ARGS, *extra]) == 0
    report: dict[str, Any] = json.loads(capsys.readouterr().out)
    return report


def test_the_same_seeds_give_the_same_tournament_for_any_jobs(capsys: pytest.CaptureFixture[str]) -> None:
    one = run_json(capsys, "--jobs", "1")
    two = run_json(capsys, "--jobs", "2")
    assert one.keys() >= KEYS
    assert one["games"] == 2 and set(one["goals"]) == {"home", "away"}
    assert len(one["goal_diff_ci95"]) == 2
    one.pop("wall_time_s"), two.pop("wall_time_s")
    assert one == two
    assert one["shots"] != {"home": 0, "away": 0}  # the games were played: the ball was kicked at a goal


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--home", "nosuch", "--away", "idle"], "--home: expected one of the teams order"),
        (["--home", "idle", "--away", "idle", "--games", "0"], "--games"),
        (["--home", "idle", "--away", "idle", "--duration", "-1"], "--duration"),
        (["--home", "idle", "--away", "idle", "--seed", "-3"], "--seed"),
        (["--home", "idle", "--away", "idle", "--jobs", "0"], "--jobs"),
        (["--home", "idle", "--away", "idle", "--address", "auto"], "--address: only with --executor ray"),
    ],
)
def test_user_mistakes_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], args: list[str], says: str
) -> None:
    with pytest.raises(SystemExit) as exited:
        code = main(["tournament", *args])
        raise SystemExit(code)
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1


def test_the_text_report_is_a_table(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["--home", "idle", "--away", "random", "--games", "1", "--duration", "1", "--jobs", "1"]
    assert main(["tournament", *args]) == 0
    out = capsys.readouterr().out
    assert out.startswith("idle (home) vs random (away): 1 games of 2v2, 1 s each, seeds 0..0")
    assert "home won 0, drew 1, lost 0" in out and "95% CI n/a (fewer than 2 games)" in out
    for row in ("goals", "shots", "passes completed", "possession", "rule violations"):
        assert f"\n{row} " in out


@pytest.mark.slow
def test_the_baseline_team_beats_a_random_one() -> None:
    # 6 games of 30 s: the baseline team scores; random robots wander and rarely touch the ball.
    specs = schedule(
        parse_team("baseline"), parse_team("random"), match="2v2", games=6, duration_s=30.0, seed=0
    )
    summary = summarise(play(specs, jobs=2))
    assert summary["wins"] >= 3 and summary["losses"] == 0
    assert summary["goal_diff_ci95"][0] > 0.0
    assert summary["possession"]["home"] > 0.5


class Broken:
    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        raise RuntimeError("a team that fails")


def test_a_game_that_fails_fails_the_tournament_without_playing_the_rest(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The workers are forked with the registry as it is here, so they know the broken team too.
    monkeypatch.setitem(TEAMS, "broken", Registered(lambda arg, color, seed: Broken(), "test"))
    specs = schedule(parse_team("broken"), parse_team("idle"), match="2v2", games=6, duration_s=30.0, seed=0)
    finished: list[int] = []
    with pytest.raises(RuntimeError, match="a team that fails"):
        play(specs, jobs=2, done=lambda record: finished.append(record.index))
    assert finished == []


def test_a_config_error_in_a_worker_comes_back_as_itself(monkeypatch: pytest.MonkeyPatch) -> None:
    """It could not be unpickled, and broke the pool (``BrokenProcessPool``) instead of saying what was wrong."""

    here = os.getpid()  # parse_team makes the team here once to check it: refused only in a worker

    def refused(arg: str | None, color: TeamColor, seed: int) -> IdleTeam:
        if os.getpid() == here:
            return IdleTeam()
        raise ConfigError("order.toml", "order[4]", "an EA the team knows", "no_such_ea")

    monkeypatch.setitem(TEAMS, "refused", Registered(refused, "test"))
    specs = schedule(parse_team("refused"), parse_team("idle"), match="2v2", games=2, duration_s=1.0, seed=0)
    with pytest.raises(ConfigError, match=r"order.toml: order\[4\]: expected an EA the team knows") as raised:
        play(specs, jobs=2)
    assert (raised.value.key, raised.value.got) == ("order[4]", "no_such_ea")


def test_a_tournament_plays_with_the_camera_it_names(monkeypatch: pytest.MonkeyPatch) -> None:
    from sim.runner import InProcessMatch

    cameras: list[str] = []

    def spy(options: Any, *args: Any, **kwargs: Any) -> Any:
        cameras.append(options.camera)
        return InProcessMatch(options, *args, **kwargs)

    monkeypatch.setattr("sim.tournament.InProcessMatch", spy)
    specs = schedule(parse_team("idle"), parse_team("idle"), match="2v2", games=2, duration_s=0.1, seed=1)
    harsh = schedule(
        parse_team("idle"), parse_team("idle"), match="2v2", games=1, duration_s=0.1, seed=1, camera="harsh"
    )
    play([*specs, *harsh], jobs=1)
    assert cameras == ["realistic", "realistic", "harsh"]


def test_record_writes_one_file_per_game_that_analyze_log_reads(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    folder = tmp_path / "games"
    argv = ["tournament", "--home", "order", "--away", "baseline", "--games", "2", "--duration", "2"]
    assert main([*argv, "--jobs", "2", "--record", str(folder), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    files = sorted(str(path) for path in folder.glob("*.mcap"))
    assert (
        report["recordings"]
        == files
        == [str(folder / "game-000-seed-0.mcap"), str(folder / "game-001-seed-1.mcap")]
    )
    assert report["recording_failures"] == []
    assert main(["analyze", "log", *files, "--json"]) == 0
    measured = json.loads(capsys.readouterr().out)
    # home plays yellow in game 0 and blue in game 1: the order-based team is measured in both
    assert measured["teams"] == [f"{files[0]}:yellow", f"{files[1]}:blue"]
    inside_a_file = folder / "game-000-seed-0.mcap" / "x"
    assert main([*argv, "--record", str(inside_a_file)]) == 2
    assert f"{inside_a_file}: --record: expected a directory" in capsys.readouterr().err


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (a file every write to fails)")
def test_a_game_whose_recording_fails_is_reported_and_exit_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """The recorder writes on a thread of its own; a full disk under one game's file is said, not lost."""
    folder = tmp_path / "games"
    folder.mkdir()
    (folder / "game-001-seed-1.mcap").symlink_to("/dev/full")  # opens, then every write fails: a full disk
    argv = ["tournament", "--home", "baseline", "--away", "idle", "--games", "2", "--duration", "1"]
    assert main([*argv, "--record", str(folder), "--json"]) == 1
    captured = capsys.readouterr()
    [failure] = json.loads(captured.out)["recording_failures"]
    assert failure["game"] == 1 and failure["file"] == str(folder / "game-001-seed-1.mcap")
    assert "No space left on device" in failure["error"] and failure["dropped"] > 0
    assert (
        f"{folder / 'game-001-seed-1.mcap'}: {failure['dropped']} messages dropped, STOPPED: " in captured.err
    )
    assert main([*argv, "--record", str(folder)]) == 1
    assert "recorded 1 of 2 games whole into" in capsys.readouterr().out


def test_ray_plays_the_same_tournament_as_the_local_pool(
    capsys: pytest.CaptureFixture[str], ray_instance: Any
) -> None:
    """Two games as tasks on a local Ray instance (the cluster extra; make test installs it), the one the Ray
    tests share (``ray_instance``, tests/sim/conftest.py): the same report."""
    local = run_json(capsys, "--jobs", "2")
    on_ray = run_json(capsys, "--jobs", "2", "--executor", "ray")
    assert (local.pop("executor"), on_ray.pop("executor")) == ("local", "ray")
    local.pop("wall_time_s"), on_ray.pop("wall_time_s")
    assert on_ray == local


def test_the_ray_executor_without_ray_is_a_user_mistake(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real_import = builtins.__import__

    def no_ray(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "ray":
            raise ImportError("no module named ray")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    specs = schedule(parse_team("idle"), parse_team("idle"), match="2v2", games=1, duration_s=1.0, seed=0)
    with pytest.raises(ConfigError, match=r"robostack\[cluster\]"):
        play(specs, executor="ray")
    with pytest.raises(ValueError, match="executor"):
        play(specs, executor="dask")
