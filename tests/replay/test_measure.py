"""p̂ and Θ measured from a recorded match (robostack/replay/measure.py, ``robostack analyze log``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.errors import ConfigError
from robostack.replay import read_log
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
        }
        assert row["judged_by_order"] == 0  # this recording has ψ at every hand-over
        if row["p_hat"] is not None:
            assert 0.0 <= row["p_hat"] <= row["p_hat_point"] <= 1.0
    assert report["running_order"][0] == "wander"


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


def test_plot_draws_the_durations_and_the_timeline(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    folder = tmp_path / "plots"
    assert main(["analyze", "log", str(recording), "--plot", str(folder), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["plots"] == [str(folder / "durations.png"), str(folder / "timeline.png")]
    for path in report["plots"]:
        assert Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
