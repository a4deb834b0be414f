"""``robostack replay FILE.mcap --order OTHER.toml [-o WHATIF.mcap]``: the recorded order-based team under
another ordering, its decisions counted against the recorded ones per EA; the what-if's file replays
identically; the recorded ordering decides nothing differently; mistakes are one line and exit 2."""

from __future__ import annotations

import json
import re
import sys
import tomllib
from pathlib import Path

import pytest
from mcap.reader import make_reader

from robostack.soccer.ordered import PAPER_ORDERING
from tests.replay.conftest import TICKS, run
from tests.replay.test_replay import rewrite, yellow_only


def _times(path: Path, topic: str) -> list[int]:
    with open(path, "rb") as file:
        return [message.log_time for _, _, message in make_reader(file).iter_messages(topics=[topic])]


@pytest.fixture(scope="module")
def yellow(recording: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The order-based team's topics alone (the baseline's replay costs most of the time)."""
    return rewrite(recording, tmp_path_factory.mktemp("whatif") / "yellow.mcap", yellow_only())


@pytest.fixture(scope="module")
def other(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's ordering with the keeper's and STOP's two EAs swapped: differs from the first STOP on."""
    text = PAPER_ORDERING.read_text()
    text = text.replace('keeper = ["wander", "goalkeeper"]', 'keeper = ["goalkeeper", "wander"]')
    text = text.replace('stop = ["keep_distance", "goalkeeper"]', 'stop = ["goalkeeper", "keep_distance"]')
    path = tmp_path_factory.mktemp("orderings") / "other.toml"
    path.write_text(text)
    return path


def test_another_ordering_decides_differently_and_its_file_replays_identically(
    yellow: Path, other: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    whatif = tmp_path / "whatif.mcap"
    code, out, err = run(capsys, str(yellow), "--order", str(other), "-o", str(whatif))
    assert code == 0, out + err
    head = out.splitlines()[0]
    assert head.startswith(f"yellow: what-if {other} (recorded: ")
    found = re.search(rf"\): (\d+)/{TICKS} ticks decided differently, (\d+)/(\d+) robot-ticks", head)
    assert found is not None, head
    assert 0 < int(found[1]) < TICKS and 0 < int(found[2]) < int(found[3])
    assert "yellow: first difference at tick " in out
    assert "recorded->other" in out and "yellow:   goalkeeper " in out
    assert "open loop" in out
    assert "wrote " in out and "(0 dropped)" in out

    code, out, err = run(capsys, str(whatif), "--check")
    assert code == 0, out + err
    assert f"yellow: identical {TICKS}/{TICKS} ticks, close identical" in out
    with open(whatif, "rb") as file:
        (_, _, config), *_ = make_reader(file).iter_messages(topics=["/yellow/config"])
    # the recorded telemetry reached the what-if's link, at the recorded times
    assert _times(whatif, "/yellow/radio/rx") == _times(yellow, "/yellow/radio/rx") != []
    team = json.loads(config.data)["team"]
    assert team["ordering_file"] == str(other)
    assert team["orderings"]["keeper"] == tomllib.loads(other.read_text())["phases"]["keeper"]


def test_the_recorded_ordering_decides_nothing_differently(
    yellow: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, str(yellow), "--order", str(PAPER_ORDERING), "--json")
    assert code == 0, out + err
    assert err == ""  # --json: no progress bar
    report = json.loads(out)
    (team,) = report["teams"]
    assert (team["ticks"], team["ticks_differing"], team["robot_ticks_differing"]) == (TICKS, 0, 0)
    assert team["first_difference"] is None and team["robots_differing"] == []
    assert team["frames_identical_ticks"] == TICKS
    assert all(count["left"] == count["taken"] == 0 for count in team["per_ea"].values())
    assert sum(count["recorded"] for count in team["per_ea"].values()) == team["robot_ticks"] > 0
    assert report["output"] is None


def test_from_and_to_count_a_window_of_the_whatif(
    yellow: Path, other: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(
        capsys, str(yellow), "--order", str(other), "--from", "1.005", "--to", "2.005", "--json"
    )
    assert code == 0
    (team,) = json.loads(out)["teams"]
    assert team["ticks"] == 100
    assert team["first_difference"] is None or 101 <= team["first_difference"]["tick"] + 100 <= 201


def test_a_baseline_team_is_skipped_or_refused(
    recording: Path, other: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, str(recording), "--order", str(other), "--team", "blue")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert "/blue/config: team.type: expected an order-based team" in err and "BaselineTeam" in err


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--order", "MISSING", "-o", "OUT"], "MISSING"),
        (["--order", "ORDER", "--team-name", "Yellow"], "--team-name: expected a converted SSL log"),
        (["--check", "-o", "OUT"], "-o/--output: only with --order"),
        (["--check", "--order", "ORDER"], "not allowed with argument"),
    ],
)
def test_mistakes_are_one_line_and_exit_2(
    yellow: Path,
    other: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    argv: list[str],
    expected: str,
) -> None:
    names = {
        "MISSING": str(tmp_path / "missing.toml"),
        "ORDER": str(other),
        "OUT": str(tmp_path / "out.mcap"),
    }
    try:
        code, out, err = run(capsys, str(yellow), *(names.get(item, item) for item in argv))
    except SystemExit as exit_:  # a usage error, from the parser
        code, (out, err) = int(str(exit_.code)), capsys.readouterr()
    assert code == 2, out + err
    assert out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert names.get(expected, expected) in err, err
    assert not (tmp_path / "out.mcap").exists()  # nothing written before the mistake was found


def test_a_progress_bar_on_a_terminal_only(
    yellow: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    code, _, err = run(capsys, str(yellow), "--check", "--to", "1")
    assert code == 0
    assert "/101 [" in err and "tick/s" in err  # a bar over the 101 ticks up to --to
    code, _, err = run(capsys, str(yellow), "--check", "--to", "1", "--json")
    assert code == 0 and err == ""
    code, _, err = run(capsys, str(yellow), "--check", "--to", "1", "--no-progress")
    assert code == 0 and err == ""


def test_every_order_based_team_by_default_the_others_named_and_skipped(
    recording: Path, other: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, str(recording), "--order", str(other), "--to", "0.5")
    assert code == 0, out
    assert out.startswith("yellow: what-if ")
    assert "blue: not order-based (robostack.soccer.baseline.team.BaselineTeam): not replayed" in out


def test_a_one_team_file_is_chosen_by_its_recorded_colour(
    yellow: Path, other: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The field daemon's file: bare topics; ``--team`` matches the colour its ``/config`` records."""
    bare = rewrite(
        yellow, tmp_path / "bare.mcap", lambda topic, index, data: data, lambda t: t.removeprefix("/yellow")
    )
    code, out, _ = run(capsys, str(bare), "--order", str(other), "--team", "yellow", "--to", "0.5")
    assert code == 0, out
    assert out.startswith("team: what-if ")
    code, out, err = run(capsys, str(bare), "--check", "--team", "blue")
    assert code == 2 and out == ""
    assert "--team: expected a colour the recording has (yellow), got 'blue'" in err


@pytest.mark.parametrize("where", ["a folder", "in no folder"])
def test_an_output_that_cannot_be_written_is_refused_before_the_replay(
    yellow: Path, other: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], where: str
) -> None:
    output = tmp_path if where == "a folder" else tmp_path / "missing" / "whatif.mcap"
    code, out, err = run(capsys, str(yellow), "--order", str(other), "-o", str(output))
    assert code == 2 and out == "", out + err  # nothing replayed
    assert len(err.strip().splitlines()) == 1, err
    assert f"{output}: -o: expected a writable file" in err, err
