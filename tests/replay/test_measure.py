"""p̂ and Θ measured from a recorded match (robostack/replay/measure.py, ``robostack analyze log``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.errors import ConfigError
from robostack.replay import read_log
from robostack.replay.log import Event, TeamLog
from robostack.replay.measure import measure


def _decisions(path: Path, team: str) -> list[dict[str, object]]:
    """Every robot entry of the team's /decisions messages, read directly."""
    log = read_log(path)
    (team_log,) = [t for t in log.teams if t.name == team]
    return [
        robot
        for event in team_log.events
        if event.topic == "/decisions"
        for robot in json.loads(event.data)["robots"]
    ]


def test_the_order_based_team_is_measured_and_the_baseline_skipped(recording: Path) -> None:
    measured = measure([str(recording)])
    assert measured.teams == (f"{recording}:yellow",)
    assert measured.skipped[0][0] == f"{recording}:blue" and "not order-based" in measured.skipped[0][1]
    robots = _decisions(recording, "yellow")
    assert measured.robot_ticks == len(robots)
    for name, counts in measured.counts.items():
        applied = sum(robot["active"] == name for robot in robots)
        assert counts.activations <= applied  # an activation is one or more ticks
        assert counts.successes + counts.failures + counts.censored == counts.activations
        psi_alone = sum(
            bool(robot["active"] == name and robot["postcondition"] and not robot["mission"])
            for robot in robots
        )
        assert len(counts.violations) == psi_alone
    assert sum(counts.activations for counts in measured.counts.values()) > 0
    assert "running" in measured.orderings and measured.orderings["running"][-1] == "shoot"


def test_two_files_add_up(recording: Path, tmp_path: Path) -> None:
    copy = tmp_path / "copy.mcap"
    copy.write_bytes(recording.read_bytes())
    once, twice = measure([str(recording)]), measure([str(recording), str(copy)], team="yellow")
    assert twice.robot_ticks == 2 * once.robot_ticks
    for name, counts in once.counts.items():
        assert twice.counts[name].activations == 2 * counts.activations
    with pytest.raises(ConfigError, match="each recording once"):
        measure([str(recording), str(recording)])


def test_no_order_based_team_is_an_error_naming_the_file(recording: Path) -> None:
    with pytest.raises(ConfigError, match="order-based team"):
        measure([str(recording)], team="blue")


def test_analyze_log_json_has_the_issue_keys(recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "log", str(recording), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {"actions", "r", "violations", "violations_by_ordering", "teams", "skipped"} <= set(report)
    for row in report["actions"].values():
        assert set(row) == {
            "activations",
            "successes",
            "failures",
            "censored",
            "p_hat",
            "p_hat_point",
            "theta_s",
            "judged_by_order",
            "progress",
        }
        assert set(row["progress"]) == {"successes", "failures", "p_hat", "p_hat_point", "theta_s"}
        assert row["judged_by_order"] == 0  # this recording has ψ at every hand-over
        for judged in (row, row["progress"]):
            if judged["p_hat"] is not None:
                assert 0.0 <= judged["p_hat"] <= judged["p_hat_point"] <= 1.0
        decided = row["successes"] + row["failures"]
        assert row["progress"]["successes"] + row["progress"]["failures"] == decided  # the same activations
    assert report["running_order"][0] == "wander"
    assert report["rule"] == "psi" and set(report["r_by_rule"]) == {"psi", "progress"}
    assert report["r"] == report["r_by_rule"]["psi"]
    survival = report["measured_survival_at"]
    if report["possession_starts"]:
        assert survival["0"] == 1.0 and list(survival.values()) == sorted(survival.values(), reverse=True)
    else:  # this 5 s has no possession start in running play: no survival, at no time
        assert survival == {}
    assert report["possession_starts"] >= report["goals_after_a_start"] >= 0
    for key in ("finite_bound_at", "asymptotic_bound_at"):  # a bound only with every p̂ and Θ measured
        assert report[key] is None or set(report[key]) == set(survival)


def test_analyze_log_text_and_mistakes(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["analyze", "log", str(recording)]) == 0
    out = capsys.readouterr().out
    assert "p̂ point" in out and "skipped, not order-based" in out
    missing = tmp_path / "missing.mcap"
    assert main(["analyze", "log", str(missing)]) == 2
    assert str(missing) in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["analyze", "log", str(recording), "--confidence", "1.5"])
    assert "expected a level in (0, 1)" in capsys.readouterr().err


def test_the_p_file_holds_the_running_orderings_bounds_for_plan_merge(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from robostack.core.planfile import load_p_hat

    out = tmp_path / "measured.toml"
    assert main(["analyze", "log", str(recording), "--json", "--p-file-out", str(out)]) == 0
    report = json.loads(capsys.readouterr().out)
    written = load_p_hat(out)
    assert set(written) <= set(report["running_order"])
    for name in report["running_order"]:
        bound = report["actions"].get(name, {}).get("p_hat")
        if bound:  # a positive bound: written, rounded down, never above it
            assert 0.0 < written[name] <= bound < written[name] + 1e-6
        else:  # none, or 0: a comment, so that plan merge says which EA has no p̂
            assert name not in written and f"# {name}:" in out.read_text()
    assert (
        main(["analyze", "log", str(recording), "--p-file-out", str(tmp_path / "no" / "such" / "dir.toml")])
        == 2
    )
    assert "--p-file-out" in capsys.readouterr().err


def test_plot_draws_the_durations_the_survival_and_the_timeline(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    folder = tmp_path / "plots"
    assert main(["analyze", "log", str(recording), "--plot", str(folder), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["plots"] == [
        str(folder / name) for name in ("durations.png", "survival.png", "timeline.png")
    ]
    for path in report["plots"]:
        assert Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _team(*messages: tuple[str, dict[str, object]]) -> TeamLog:
    """A team's log made of ``(topic, document)`` messages, 10 ms apart."""
    team = TeamLog("/yellow")
    for index, (topic, document) in enumerate(messages):
        team.events.append(Event(topic, index * 10_000_000, json.dumps(document).encode(), None))
    return team


def _world(t: float, phase: str, holder: str | None) -> tuple[str, dict[str, object]]:
    """A /world tick with one robot a side; ``holder`` (ours, theirs, None) has the ball at its dribbler."""
    ours = {"id": 0, "x": 0.0, "y": 0.0, "theta": 0.0}
    theirs = {"id": 0, "x": 2.0, "y": 0.0, "theta": math.pi}
    ball = {"ours": (0.095, 0.0), "theirs": (2.0 - 0.095, 0.0), None: (1.0, 1.0)}[holder]
    return "/world", {
        "t": t,
        "phase": phase,
        "ours": [ours],
        "theirs": [theirs],
        "ball": {"x": ball[0], "y": ball[1]},
    }


def test_time_to_goal_runs_on_the_running_clock_from_each_possession_start() -> None:
    from robostack.replay.measure import _to_goal

    messages = [
        _world(0.0, "RUNNING", None),  # nobody holds it
        _world(0.1, "RUNNING", "ours"),  # start 1, clock 0.1
        _world(0.2, "RUNNING", "ours"),  # still ours: no new start
        _world(0.3, "RUNNING", "theirs"),
        _world(0.4, "STOP", None),  # clock 0.4; stops while not running
        _world(5.0, "RUNNING", "ours"),  # clock still 0.4: start 2 (play resumed)
        _world(5.3, "STOP", None),  # clock 0.7: our goal seen at it (the mission in /decisions)
        _world(9.0, "RUNNING", "ours"),  # start 3 at 0.7
        _world(9.2, "RUNNING", None),  # clock 0.9: the record ends, start 3 censored
    ]
    to_goal = _to_goal(_team(*messages), "test.mcap", goals_at={5.3})
    assert to_goal.goals == 1
    assert to_goal.observed == (True, True, False)
    assert to_goal.times == pytest.approx((0.6, 0.3, 0.2))


def test_the_time_to_goal_is_reported_beside_both_bounds_at_the_same_times() -> None:
    from types import SimpleNamespace

    from robostack.cli.analyze import _time_to_mission
    from robostack.core import analysis
    from robostack.replay.measure import ToGoal

    measured = SimpleNamespace(to_goal=ToGoal((1.0, 2.0, 4.0), (True, False, True), goals=2))
    p, theta = [0.9, 0.5], [0.4, 1.5]
    report = _time_to_mission(measured, p, theta, [0.0, 1.5, 3.0, 5.0])
    assert report["measured_survival_at"] == pytest.approx({"0": 1.0, "1.5": 2 / 3, "3": 2 / 3, "5": 0.0})
    assert report["finite_bound_at"] == {
        f"{t:g}": analysis.finite_bound(p, theta, t) for t in (0.0, 1.5, 3.0, 5.0)
    }
    assert report["asymptotic_bound_at"]["3"] == analysis.asymptotic_bound(p, theta, 3.0)
    assert (report["possession_starts"], report["goals"], report["goals_after_a_start"]) == (3, 2, 2)
    assert report["theta_max_s"] == 1.5
    unmeasured = _time_to_mission(measured, None, None, None)  # no r: the survival alone, on a default grid
    assert unmeasured["finite_bound_at"] is None and unmeasured["asymptotic_bound_at"] is None
    grid = list(unmeasured["measured_survival_at"])
    # round steps up to the longest sample (4 s), not past it: there the curve would only carry its last value
    assert grid == ["0", "0.5", "1", "1.5", "2", "2.5", "3", "3.5", "4"]


def test_a_broken_world_message_is_an_error_naming_the_file_and_the_message() -> None:
    from robostack.replay.measure import _to_goal

    ball = {"x": 0.0, "y": 0.0}
    for robots in ([{"x": 0.0, "y": 0.0, "theta": 0.0}], [[0.0, 0.0]]):  # no id; not an object
        broken = _team(("/world", {"t": 0.0, "phase": "RUNNING", "ours": robots, "ball": ball}))
        with pytest.raises(ConfigError, match=r"bad\.mcap.*/yellow/world at 0 ns"):
            _to_goal(broken, "bad.mcap", goals_at=())
    garbage = TeamLog("/yellow")
    garbage.events.append(Event("/world", 5, b"\xff not json", None))
    with pytest.raises(ConfigError, match="a JSON message"):
        _to_goal(garbage, "bad.mcap", goals_at=())


def test_no_output_overwrites_a_recording_read(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = tmp_path / "copy.mcap"
    copy.write_bytes(recording.read_bytes())
    plots = tmp_path / "plots"
    plots.mkdir()
    (plots / "survival.png").symlink_to(copy)  # --plot plots/ would write survival.png over the recording
    for flag, target in (("--p-file-out", copy), ("--plot", plots)):
        with pytest.raises(SystemExit) as stop:
            main(["analyze", "log", str(recording), str(copy), flag, str(target)])
        err = capsys.readouterr().err
        assert stop.value.code == 2 and err.count("\n") == 1
        assert f"{flag}: the recording {copy} itself (it would be overwritten)" in err
        assert copy.read_bytes() == recording.read_bytes()


def test_no_possession_start_is_said_and_no_survival_reported(capsys: pytest.CaptureFixture[str]) -> None:
    from types import SimpleNamespace

    from robostack.cli.analyze import _print_time_to_mission, _time_to_mission
    from robostack.replay.measure import ToGoal

    measured = SimpleNamespace(to_goal=ToGoal((), (), goals=0))
    for times in (None, [0.0, 1.0]):
        report = _time_to_mission(measured, [0.9], [1.0], times)
        assert report["possession_starts"] == 0 and report["measured_survival_at"] == {}
        assert report["finite_bound_at"] == report["asymptotic_bound_at"] == {}
        _print_time_to_mission(report, "psi")
        out = capsys.readouterr().out
        assert "no samples" in out and "t [s]" not in out and "1e-10" not in out


def test_no_possession_start_draws_the_fact_not_a_flat_curve(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from types import SimpleNamespace

    from robostack.cli import analyze
    from robostack.replay.measure import ToGoal

    drawn: list[list[str]] = []

    def save(plt: object, figure: object, path: str | Path, **_: object) -> str:
        drawn.append([text.get_text() for panel in figure.axes for text in panel.texts])  # type: ignore[attr-defined]
        return str(path)

    monkeypatch.setattr(analyze, "_save", save)
    measured = SimpleNamespace(to_goal=ToGoal((), (), goals=0))
    report = analyze._time_to_mission(measured, [0.9], [1.0], None)
    analyze._plot_survival(analyze._pyplot(), tmp_path / "survival.png", measured, report, None)
    assert drawn == [["no possession start in running play: no time to our goal"]]


def test_the_p_file_is_not_one_of_the_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plots = tmp_path / "plots"
    with pytest.raises(SystemExit) as stop:
        main(
            [
                "analyze",
                "log",
                str(tmp_path / "a.mcap"),
                "--plot",
                str(plots),
                "--p-file-out",
                str(plots / "survival.png"),
            ]
        )
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "--p-file-out: expected a file other than --plot's survival.png" in err
