"""``robostack analyze``: JSON keys exactly as documented, numbers from the core, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.core import analysis


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_bound_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, "analyze", "bound", "--p", "0.9,0.8,0.7", "--theta", "2.0", "--t", "60", "--json"
    )
    assert code == 0
    result = json.loads(out)
    assert list(result) == [
        "r",
        "C",
        "theta_max",
        "t",
        "asymptotic_bound",
        "finite_bound",
        "sorted",
        "expected_symbols",
    ]
    p = [0.9, 0.8, 0.7]
    assert result["r"] == analysis.rate(p)
    assert result["finite_bound"] == analysis.finite_bound(p, 2.0, 60.0)
    assert result["theta_max"] == 2.0 and result["sorted"] is True


def test_bound_per_action_theta_and_infinite_c(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "bound", "--p", "0.5,1", "--theta", "1,3", "--t", "7", "--json")
    result = json.loads(out)
    assert code == 0 and result["theta_max"] == 3.0
    assert result["C"] is None and result["finite_bound"] == 1.0  # C = ∞ is written as null


def test_bound_table(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "bound", "--p", "0.9", "--theta", "1", "--t", "3")
    assert code == 0 and "finite_bound" in out and "0.001" in out


def test_complexity_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "complexity", "--actions", "9", "--state-bits", "100", "--json")
    result = json.loads(out)
    assert code == 0
    assert list(result) == [
        "order_based_bits",
        "order_based_upper_bits",
        "conventional_log2_bits",
        "split_increment_bits",
    ]
    assert result["order_based_bits"] == pytest.approx(18.469, abs=1e-3)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["bound", "--p", "0.9,1.2", "--theta", "1", "--t", "1"], "--p: expected probabilities in (0, 1]"),
        (
            ["bound", "--p", "0.9,x", "--theta", "1", "--t", "1"],
            "--p: expected comma-separated numbers, got 'x'",
        ),
        (["bound", "--p", "0.9,0.8", "--theta", "1,2,3", "--t", "1"], "--theta: expected 1 or 2 values"),
        (["bound", "--p", "0.9", "--theta", "0", "--t", "1"], "--theta: expected durations > 0 s"),
        (["bound", "--p", "0.9", "--theta", "1", "--t", "-1"], "--t: expected a time >= 0 s"),
        (["bound", "--p", "0.9", "--theta", "1"], "the following arguments are required: --t"),
        (["complexity", "--actions", "0", "--state-bits", "3"], "--actions: expected a number of EAs >= 1"),
        (
            ["simulate", "--p", "0.9", "--theta", "1", "--trials", "0"],
            "--trials: expected a number of runs in [1, 10000000]",
        ),
        (
            ["simulate", "--p", "0.9", "--theta", "1", "--trials", "10000000000000"],
            "--trials: expected a number of runs in [1, 10000000] (memory)",
        ),
        (["simulate", "--p", "0.9", "--theta", "1", "--seed", "-1"], "--seed: expected a seed >= 0, got -1"),
        (
            ["simulate", "--p", "0.9", "--theta", "1", "--max-symbols", "-5"],
            "--max-symbols: expected a number of symbols >= 1, got -5",
        ),
    ],
)
def test_mistakes_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["analyze", *argv])
    err = capsys.readouterr().err
    assert stop.value.code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_simulate_json_against_both_bounds(capsys: pytest.CaptureFixture[str]) -> None:
    argv = [
        "analyze",
        "simulate",
        "--p",
        "0.9,0.6,0.8",
        "--theta",
        "1,2,0.5",
        "--trials",
        "5000",
        "--seed",
        "4",
    ]
    code, out, _ = run(capsys, *argv, "--json")
    result = json.loads(out)
    assert code == 0
    assert result["bound_exceeded"] == 0 and result["censored"] == 0
    assert len(result["points"]) == 11 and result["points"][0]["survival"] == 1.0
    for point in result["points"]:
        assert point["finite_bound"] == analysis.finite_bound([0.9, 0.6, 0.8], [1, 2, 0.5], point["t"])
    assert abs(result["mean_symbols"] - result["expected_symbols"]) < 0.2
    # seeded: the same command prints the same numbers
    assert run(capsys, *argv, "--json")[1] == out


def test_simulate_table_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    plot = tmp_path / "survival.png"
    argv = ["analyze", "simulate", "--p", "0.7,0.5", "--theta", "1", "--trials", "500", "--t", "0,2,5"]
    code, out, _ = run(capsys, *argv, "--plot", str(plot))
    assert code == 0
    assert "the finite bound holds at every point" in out and str(plot) in out
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_to_an_unwritable_place_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    target = tmp_path / "missing" / "x.png"
    argv = ["analyze", "simulate", "--p", "0.7", "--theta", "1", "--trials", "10", "--plot", str(target)]
    code, _, err = run(capsys, *argv)
    assert code == 2 and "x.png: expected a writable path for the plot" in err


def test_console_script_runs_without_traceback() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "robostack.cli", "analyze", "bound", "--p", "2", "--theta", "1", "--t", "1"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 2
    assert "--p: expected probabilities" in done.stderr and "Traceback" not in done.stderr


@pytest.mark.parametrize("theta", ["1e-300", "5e-324", "1e-10"])
def test_bound_with_a_tiny_theta_is_the_limit_not_an_overflow(
    capsys: pytest.CaptureFixture[str], theta: str
) -> None:
    code, out, err = run(
        capsys, "analyze", "bound", "--p", "0.9,0.5", "--theta", theta, "--t", "100", "--json"
    )
    assert code == 0 and err == ""
    result = json.loads(out)
    assert result["finite_bound"] == result["asymptotic_bound"] == 0.0


def test_simulate_plot_refuses_a_directory_and_names_the_file_it_wrote(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    pytest.importorskip("matplotlib")
    argv = ["analyze", "simulate", "--p", "0.9", "--theta", "1", "--trials", "10", "--plot"]
    code, _, err = run(capsys, *argv, str(tmp_path))
    assert code == 2 and f"{tmp_path}: --plot: expected a file for the plot" in err
    assert err.count("\n") == 1 and list(tmp_path.iterdir()) == []
    code, out, _ = run(capsys, *argv, str(tmp_path / "survival"))  # no suffix: matplotlib's .png, said
    assert code == 0 and f"plot written to {tmp_path / 'survival.png'}\n" in out
    assert [path.name for path in tmp_path.iterdir()] == ["survival.png"]
    code, _, err = run(capsys, *argv, str(tmp_path / "survival.v2"))  # a format matplotlib does not write
    assert code == 2 and "survival.v2: expected a file name matplotlib can write" in err


def test_simulate_says_where_the_measured_value_is_above_the_finite_bound(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["analyze", "simulate", "--p", "0.9", "--theta", "1", "--trials", "10"]
    code, out, _ = run(capsys, *argv)  # 2 of 10 runs past t = 1 s, against a bound of 0.1
    assert code == 0 and "holds at every point" not in out
    assert "above the finite bound at t = 1, 1.2, 1.4, 1.6, 1.8 s, within 3 σ of the Monte-Carlo's" in out
    result = json.loads(run(capsys, *argv, "--json")[1])
    assert result["above_bound"] == 5 and result["bound_exceeded"] == 0


def test_a_share_every_run_agrees_on_is_not_beyond_the_bound_by_itself(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Both of 2 runs still going at t = 1.5 s where the bound is 0.5 (a 1-in-4 draw): above it, not beyond 3 σ.
    The binomial standard error is 0 there; the Wilson score interval is not."""
    argv = ["analyze", "simulate", "--p", "0.5", "--theta", "1", "--trials", "2", "--t", "1.5", "--seed", "4"]
    result = json.loads(run(capsys, *argv, "--json")[1])
    [point] = result["points"]
    assert (point["survival"], point["finite_bound"], point["survival_stderr"]) == (1.0, 0.5, 0.0)
    assert result["above_bound"] == 1 and result["bound_exceeded"] == 0


@pytest.mark.parametrize(("successes", "trials"), [(0, 1), (2, 2), (2, 10), (500, 1000), (9999, 10000)])
def test_the_wilson_lower_end_is_scipys(successes: int, trials: int) -> None:
    from scipy.stats import binomtest, norm

    from robostack.cli.analyze import _wilson_low

    level = 2.0 * norm.cdf(3.0) - 1.0  # 3 σ, two-sided
    low = binomtest(successes, trials).proportion_ci(confidence_level=level, method="wilson").low
    assert _wilson_low(successes / trials, trials) == pytest.approx(low, abs=1e-12)


def test_log_help_says_which_durations_each_rule_reads_theta_from(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["analyze", "log", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "Θ as a high quantile of the durations (--rule psi: the successes'; --rule progress: every" in text


def test_simulate_judges_the_bound_only_where_censored_runs_leave_the_survival_measured(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Runs cut after 2 symbols stand at "not done" for ever: from t = 3 s their share (≈ 0.25) is far above the
    exact survival and the bound (0.125 and less), which was reported as the theorem failing."""
    argv = ["analyze", "simulate", "--p", "0.5", "--theta", "1", "--max-symbols", "2", "--t", "0,1,2,3,5,8"]
    result = json.loads(run(capsys, *argv, "--json")[1])
    assert result["measured_until_s"] == 2.0 and result["bound_exceeded"] == 0
    assert [point["measured"] for point in result["points"]] == [True, True, True, False, False, False]
    code, out, _ = run(capsys, *argv)
    assert code == 0 and "not measured past 2 s, where the first run was cut at --max-symbols 2" in out
