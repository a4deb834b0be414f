"""``robostack search``: the merges ranked by r, the best played beside the reference, the report's numbers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from robostack.cli import main
from robostack.core.planfile import load_phase_orderings
from robostack.soccer.ordered import PAPER_ORDERING

PLANS = Path(PAPER_ORDERING).parent / "plans.toml"
P_HAT = {
    "wander": 0.9,
    "acquire_to_maneuver": 0.7,
    "maneuver": 0.6,
    "acquire_for_passing": 0.5,
    "pass": 0.4,
    "defense": 0.3,
    "avoid_collision": 0.8,
    "acquire_for_shooting": 0.45,
    "shoot": 0.2,
}


@pytest.fixture
def p_file(tmp_path: Path) -> Path:
    path = tmp_path / "measured.toml"
    path.write_text("".join(f"{name} = {value}\n" for name, value in P_HAT.items()), encoding="utf-8")
    return path


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> Any:
    assert main(list(argv)) == 0
    return json.loads(capsys.readouterr().out)


def test_the_best_merges_are_played_beside_the_reference(
    p_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "orderings"
    common = ["--plans", str(PLANS), "--p-file", str(p_file)]
    ranked = _json(capsys, "plan", "merge", str(PLANS), "--p-file", str(p_file), "--json")
    report = _json(
        capsys,
        "search",
        *common,
        "--top",
        "2",
        "--games",
        "2",
        "--duration",
        "2",
        "--jobs",
        "1",
        "--out",
        str(out),
        "--json",
    )
    assert report["merges"] == ranked["count"] == 420
    *merges, reference = report["candidates"]
    assert [c["ordering"] for c in merges] == ranked["orderings"][:2]  # the same ranking as plan merge
    assert [c["rank"] for c in merges] == [1, 2] and merges[0]["r"] == pytest.approx(ranked["r"][0])
    order, phases = load_phase_orderings(PAPER_ORDERING)
    assert reference["reference"] and reference["ordering"] == list(order)
    assert reference["rank"] == ranked["orderings"].index(list(order)) + 1
    assert reference["r"] >= merges[0]["r"]
    for candidate in merges:  # a file that plays the merge with the reference's set pieces
        assert load_phase_orderings(candidate["file"]) == (tuple(candidate["ordering"]), phases)
        assert Path(candidate["file"]).parent == out
        assert len(candidate["vs_reference_ci95"]) == 2
    for candidate in report["candidates"]:
        assert candidate["games"] == 2 and candidate["wins"] + candidate["draws"] + candidate["losses"] == 2
    assert "vs_reference_mean" not in reference


def test_a_candidate_equal_to_the_reference_differs_by_nothing(
    p_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The same ordering and seeds play the same games: the paired difference is exactly 0."""
    order, _ = load_phase_orderings(PAPER_ORDERING)
    plans = tmp_path / "one.toml"
    plans.write_text(f'mission = "goal_scored"\n[plans]\nA = {json.dumps(list(order))}\n', encoding="utf-8")
    argv = ["search", "--plans", str(plans), "--p-file", str(p_file), "--top", "1", "--games", "2"]
    report = _json(capsys, *argv, "--duration", "2", "--jobs", "1", "--out", str(tmp_path / "o"), "--json")
    merge, reference = report["candidates"]
    assert report["merges"] == 1 and merge["ordering"] == reference["ordering"] and reference["rank"] == 1
    assert merge["vs_reference_mean"] == 0.0 and merge["vs_reference_ci95"] == [0.0, 0.0]
    assert merge["goals"] == reference["goals"]


@pytest.mark.parametrize(
    ("extra", "says"),
    [
        (["--top", "0"], "--top: expected at least 1"),
        (["--games", "0"], "--games: expected at least 1"),
        (["--address", "auto"], "--address: only with --executor ray"),
        (["--against", "nosuch"], "--against"),
    ],
)
def test_user_mistakes_are_one_line_and_exit_2(
    p_file: Path, capsys: pytest.CaptureFixture[str], extra: list[str], says: str
) -> None:
    with pytest.raises(SystemExit) as exited:
        raise SystemExit(main(["search", "--plans", str(PLANS), "--p-file", str(p_file), *extra]))
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1


def test_a_p_file_without_every_ea_names_the_missing_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    partial = tmp_path / "partial.toml"
    partial.write_text("wander = 0.5\n", encoding="utf-8")
    assert main(["search", "--plans", str(PLANS), "--p-file", str(partial)]) == 2
    err = capsys.readouterr().err
    assert str(partial) in err and "a p̂ for every EA" in err


def test_the_search_on_ray_is_the_search_on_the_local_pool(
    p_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], ray_instance: Any
) -> None:
    """On the shared local instance (``ray_instance``, tests/sim/conftest.py)."""
    argv = ["search", "--plans", str(PLANS), "--p-file", str(p_file), "--top", "1", "--games", "2"]
    argv += ["--duration", "3", "--jobs", "2", "--out", str(tmp_path / "o"), "--json"]
    local = _json(capsys, *argv)
    on_ray = _json(capsys, *argv, "--executor", "ray")
    for report in (local, on_ray):
        report.pop("wall_time_s"), report.pop("executor")
    assert on_ray == local
