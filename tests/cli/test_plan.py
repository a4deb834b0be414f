"""``robostack plan merge|check``: JSON keys exactly as documented, exit codes 0/1/2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.core import analysis

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "plans"
PLANS = str(EXAMPLES / "soccer.toml")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_merge_lists_every_distinct_ordering(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "plan", "merge", PLANS, "--json")
    result = json.loads(out)
    assert code == 0 and list(result) == ["count", "orderings"]
    assert result["count"] == len(result["orderings"]) > 1
    assert len({tuple(order) for order in result["orderings"]}) == result["count"]


def test_merge_ranks_by_rate_with_a_p_file(capsys: pytest.CaptureFixture[str]) -> None:
    p_file = str(EXAMPLES / "soccer_p_hat.toml")
    code, out, _ = run(capsys, "plan", "merge", PLANS, "--p-file", p_file, "--top", "3", "--json")
    result = json.loads(out)
    assert code == 0 and list(result) == ["count", "orderings", "r", "best", "best_r"]
    assert len(result["orderings"]) == 3 and result["count"] > 3
    assert result["r"] == sorted(result["r"])
    assert result["best"] == result["orderings"][0] and result["best_r"] == result["r"][0]
    p_hat = {"wander": 0.95, "acquire_to_maneuver": 0.7, "maneuver": 0.8, "acquire_to_pass": 0.7, "pass": 0.6}
    p_hat |= {"defend": 0.7, "avoid_collision": 0.95, "acquire_to_shoot": 0.7, "shoot": 0.5}
    assert result["best_r"] == analysis.rate([p_hat[name] for name in result["best"]])
    # the best of *all* merges, not only of the listed ones
    _, everything, _ = run(capsys, "plan", "merge", PLANS, "--p-file", p_file, "--json")
    assert min(json.loads(everything)["r"]) == result["best_r"]


def test_merge_text(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "plan", "merge", PLANS, "--top", "2")
    assert code == 0 and "distinct orderings from 4 plans" in out and "more (--top)" in out


def test_check_the_papers_ordering(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, "plan", "check", str(EXAMPLES / "soccer_order.toml"), "--plans", PLANS, "--json"
    )
    assert code == 0 and json.loads(out) == {"ok": True, "violations": []}


def test_check_a_bad_ordering_exits_1_naming_violators(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    order = tmp_path / "order.toml"
    order.write_text('order = ["shoot", "wander", "acquire_to_shoot", "defend"]\n')
    code, out, _ = run(capsys, "plan", "check", str(order), "--plans", PLANS, "--json")
    result = json.loads(out)
    assert code == 1 and result["ok"] is False
    assert [v["action"] for v in result["violations"]] == ["wander", "acquire_to_shoot", "defend"]
    code, out, _ = run(capsys, "plan", "check", str(order), "--plans", PLANS)
    assert code == 1 and "defend: at position 4 of 4" in out


def test_check_an_ea_the_plans_never_name_is_a_mistake_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    order = tmp_path / "order.toml"
    order.write_text('order = ["wandr", "shoot"]\n')
    code, out, err = run(capsys, "plan", "check", str(order), "--plans", PLANS)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"{order}: order[0]: expected an EA {PLANS} names (" in err and "shoot, wander)" in err
    assert err.endswith(", got 'wandr'\n")


@pytest.mark.parametrize(
    ("files", "message"),
    [
        (
            {"plans.toml": 'mission = "g"\n[plans]\nA = ["a", "a"]\n'},
            "plans.toml: plans.A[1]: expected each EA once",
        ),
        ({"plans.toml": "mission = \n"}, "plans.toml: expected valid TOML"),
        ({}, "plans.toml: expected an existing TOML file"),
    ],
)
def test_mistakes_exit_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, files: dict[str, str], message: str
) -> None:
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    code, out, err = run(capsys, "plan", "merge", str(tmp_path / "plans.toml"))
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_p_file_mistakes_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p_file = tmp_path / "p.toml"
    p_file.write_text("wander = 1.5\n")
    code, _, err = run(capsys, "plan", "merge", PLANS, "--p-file", str(p_file))
    assert code == 2 and "p.toml: wander: expected a probability p̂ in (0, 1], got 1.5" in err
    p_file.write_text("wander = 0.5\n")
    code, _, err = run(capsys, "plan", "merge", PLANS, "--p-file", str(p_file))
    assert code == 2 and "expected a p̂ for every EA the plans mention" in err


def _one_ea_plans(tmp_path: Path, count: int) -> str:
    path = tmp_path / "many.toml"
    lines = ['mission = "done"', "[plans]", *(f'P{index} = ["a{index}"]' for index in range(count))]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("count", [10, 14])
def test_merge_refuses_factorially_many_orderings_naming_max(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, count: int
) -> None:
    """10 one-EA plans merge into 10! orderings (23 s and 1.8 GB before the limit); 14 never ended."""
    code, out, err = run(capsys, "plan", "merge", _one_ea_plans(tmp_path, count))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "more than 100000 distinct orderings" in err and "--max" in err


def test_merge_with_max_raised_lists_them_all(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = _one_ea_plans(tmp_path, 6)
    code, _, err = run(capsys, "plan", "merge", path, "--max", "100", "--json")
    assert code == 2 and "more than 100 distinct" in err
    code, out, _ = run(capsys, "plan", "merge", path, "--max", "720", "--json")
    assert code == 0 and json.loads(out)["count"] == 720
    code, _, err = run(capsys, "plan", "merge", path, "--max", "-1")
    assert code == 2 and "--max" in err


def test_merge_refuses_many_plans_of_shared_eas_for_the_work() -> None:
    from robostack.core.plans import MergeLimitError, enumerate_merges

    with pytest.raises(MergeLimitError, match="steps"):
        enumerate_merges({f"P{index}": ("a", "b", "c") for index in range(14)})
    assert enumerate_merges({f"P{index}": ("a", "b", "c") for index in range(5)}) == [("a", "b", "c")]
