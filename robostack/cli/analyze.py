"""``robostack analyze``: Theorem 1's bounds, coding complexity, a Monte-Carlo of the worst-case chain, and
p̂ and Θ measured from recordings (``analyze log``)."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from robostack.cli._common import Parser, float_list, print_json, print_result, print_table, seed
from robostack.core import analysis
from robostack.errors import ConfigError

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "Theorem 1 bounds, coding complexity, Monte-Carlo of the chain, p̂ and Θ measured from recordings"
MAX_TRIALS = 10_000_000
"""The most runs ``analyze simulate`` holds in memory at once (about 60 bytes each: 0.6 GB)."""
LOG_PLOTS = ("durations.png", "survival.png", "timeline.png")
"""The files ``analyze log --plot DIR`` writes into DIR."""


def _chain_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--p", type=float_list, required=True, help="p̂ of each EA, lowest priority first: 0.9,0.8,..."
    )
    parser.add_argument(
        "--theta", type=float_list, required=True, help="Θ in seconds: one for all, or one per EA"
    )
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")


def _checked_chain(
    parser: argparse.ArgumentParser, args: argparse.Namespace
) -> tuple[list[float], list[float]]:
    p, theta = args.p, args.theta
    for index, value in enumerate(p):
        if not 0.0 < value <= 1.0:
            parser.error(f"--p: expected probabilities in (0, 1], item {index + 1} is {value:g}")
    if len(theta) not in (1, len(p)):
        parser.error(f"--theta: expected 1 or {len(p)} values (one per --p), got {len(theta)}")
    for index, value in enumerate(theta):
        if not value > 0.0:
            parser.error(f"--theta: expected durations > 0 s, item {index + 1} is {value:g}")
    return p, theta * len(p) if len(theta) == 1 else theta


def _bound(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    p, theta = _checked_chain(parser, args)
    if not (math.isfinite(args.t) and args.t >= 0.0):
        parser.error(f"--t: expected a time >= 0 s, got {args.t:g}")
    result = {
        "r": analysis.rate(p),
        "C": analysis.bound_constant(p),
        "theta_max": max(theta),
        "t": args.t,
        "asymptotic_bound": analysis.asymptotic_bound(p, theta, args.t),
        "finite_bound": analysis.finite_bound(p, theta, args.t),
        "sorted": analysis.is_sorted(p),
        "expected_symbols": analysis.expected_symbols(p),
    }
    print_result(result, as_json=args.json)
    return 0


def _complexity(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if args.actions < 1:
        parser.error(f"--actions: expected a number of EAs >= 1, got {args.actions}")
    if args.state_bits < 0:
        parser.error(f"--state-bits: expected a number of bits >= 0, got {args.state_bits}")
    result = {
        "order_based_bits": analysis.order_based_bits(args.actions),
        "order_based_upper_bits": analysis.order_based_upper_bits(args.actions),
        "conventional_log2_bits": analysis.conventional_log2_bits(args.actions, args.state_bits),
        "split_increment_bits": analysis.split_increment_bits(args.actions),
    }
    print_result(result, as_json=args.json)
    return 0


def _simulate(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    p, theta = _checked_chain(parser, args)
    if not 1 <= args.trials <= MAX_TRIALS:
        parser.error(f"--trials: expected a number of runs in [1, {MAX_TRIALS}] (memory), got {args.trials}")
    if args.max_symbols < 1:
        parser.error(f"--max-symbols: expected a number of symbols >= 1, got {args.max_symbols}")
    plot = _plot_file(args.plot) if args.plot else None
    sample = analysis.simulate_chain(p, theta, args.trials, args.seed, max_symbols=args.max_symbols)
    theta_max = max(theta)
    done = np.isfinite(sample.times)  # the runs not censored
    finished = sample.times[done]
    if args.t is not None:
        times = args.t
        if any(not value >= 0.0 for value in times):
            parser.error("--t: expected times >= 0 s")
    else:
        horizon = float(np.quantile(finished, 0.99)) if finished.size else theta_max
        times = _round_grid(horizon, steps=10)
    points = []
    for t in times:
        survival = sample.survival(t)
        points.append(
            {
                "t": t,
                "survival": survival,
                "survival_stderr": math.sqrt(survival * (1.0 - survival) / args.trials),
                "measured": t <= sample.measured_until,  # past a censored run's cut the share is biased up
                "asymptotic_bound": analysis.asymptotic_bound(p, theta, t),
                "finite_bound": analysis.finite_bound(p, theta, t),
            }
        )
    above = [point for point in points if point["measured"] and point["survival"] > point["finite_bound"]]
    beyond = [point for point in above if _wilson_low(point["survival"], args.trials) > point["finite_bound"]]
    result = {
        "trials": args.trials,
        "seed": args.seed,
        "r": analysis.rate(p),
        "C": analysis.bound_constant(p),
        "theta_max": theta_max,
        "expected_symbols": analysis.expected_symbols(p),
        "mean_symbols": float(sample.symbols[done].mean()) if finished.size else math.inf,
        "mean_time_s": float(finished.mean()) if finished.size else math.inf,
        "censored": sample.censored,
        "measured_until_s": sample.measured_until,
        "bound_exceeded": len(beyond),
        "above_bound": len(above),
        "points": points,
    }
    if plot is not None:
        plot = _plot(plot, sample, p, theta, max(times))
    if args.json:
        print_json(result)
        return 0
    print(
        f"worst-case chain of {len(p)} EAs, {args.trials} runs (seed {args.seed}): "
        f"r = {result['r']:.6g}, C = {result['C']:.6g}, Θ_M = {theta_max:g} s"
    )
    finished_runs = " (of the finished runs)" if sample.censored else ""
    print(
        f"mean time to mission{finished_runs} {result['mean_time_s']:.4g} s; symbols {result['mean_symbols']:.4g} "
        f"measured, {result['expected_symbols']:.4g} expected; censored runs: {sample.censored}"
    )
    print_table(
        [
            (pt["t"], pt["survival"] if pt["measured"] else "—", pt["asymptotic_bound"], pt["finite_bound"])
            for pt in points
        ],
        header=("t [s]", "measured P(not done)", "r^(t/Θ_M)", "min(1, C r^⌊t/Θ_M⌋)"),
    )
    verdict = _verdict(above, beyond)
    if any(not point["measured"] for point in points):
        verdict += (
            f" (— : not measured past {sample.measured_until:g} s, where the first run was cut at --max-symbols "
            f"{args.max_symbols})"
        )
    print(verdict + (f"; plot written to {plot}" if plot is not None else ""))
    return 0


def _wilson_low(share: float, trials: int, z: float = 3.0) -> float:
    """The lower end of the Wilson score interval at ``z`` σ for a share measured in ``trials`` runs: the least
    true share the runs make plausible. Unlike ``share − z·√(share(1−share)/n)`` it does not shrink to the share
    itself when the runs all agree (a share of 0 or 1 from a few runs says little)."""
    z2n = z * z / trials
    centre = share + z2n / 2.0
    spread = z * math.sqrt(share * (1.0 - share) / trials + z2n / (4.0 * trials))
    return (centre - spread) / (1.0 + z2n)


def _verdict(above: list[dict[str, float]], beyond: list[dict[str, float]]) -> str:
    """The points where the measured survival is above the finite bound, and which of them by more than 3 σ
    of the Monte-Carlo's sampling error (``bound_exceeded``; the Wilson score interval's lower end above the
    bound): a bound that holds can be above that few times."""
    if not above:
        return "the finite bound holds at every point"
    where = ", ".join(f"{point['t']:g}" for point in above)
    if not beyond:
        return (
            f"the measured value is above the finite bound at t = {where} s, "
            "within 3 σ of the Monte-Carlo's sampling error"
        )
    far = ", ".join(f"{point['t']:g}" for point in beyond)
    return (
        f"the measured value is above the finite bound at t = {where} s, "
        f"beyond 3 σ of the Monte-Carlo's sampling error at t = {far} s"
    )


def _plot_file(path: str) -> str:
    """The file ``--plot PATH`` writes: never a directory; a name without a suffix gets ``.png`` here (matplotlib
    would add it itself), so that the report names the file written."""
    if os.path.isdir(path):
        raise ConfigError(path, "--plot", "a file for the plot (e.g. survival.png), not a directory")
    return path if Path(path).suffix else f"{path}.png"


def _not_an_input(parser: argparse.ArgumentParser, files: Sequence[str], key: str, path: str) -> None:
    """Refuse to write ``path`` (``key``) over one of the recordings read, as ``replay -o`` does."""
    # imported here: the recording package loads mcap, which not every command needs
    from robostack.recording.output import same_file

    for file in files:
        if same_file(path, file):
            parser.error(f"{key}: the recording {file} itself (it would be overwritten)")


def _round_grid(horizon: float, steps: int) -> list[float]:
    """``steps + 1`` times from 0 in a round step (1, 2 or 5 × 10^k s) that reaches ``horizon``."""
    raw = max(horizon, 1e-9) / steps
    magnitude = 10.0 ** math.floor(math.log10(raw))
    step = next(m * magnitude for m in (1.0, 2.0, 5.0, 10.0) if m * magnitude >= raw)
    return [round(k * step, 12) for k in range(steps + 1)]


def _plot(path: str, sample: analysis.ChainSample, p: list[float], theta: list[float], horizon: float) -> str:
    plt = _pyplot()
    grid = np.linspace(0.0, max(horizon, 1e-9), 400)
    measured = [sample.survival(float(t)) for t in grid]
    figure, axes = plt.subplots(figsize=(7, 4.5))
    axes.step(grid, measured, where="post", label=f"measured ({sample.times.size} runs)")
    axes.plot(grid, [analysis.asymptotic_bound(p, theta, float(t)) for t in grid], label="r^(t/Θ_M)")
    axes.plot(grid, [analysis.finite_bound(p, theta, float(t)) for t in grid], label="min(1, C r^⌊t/Θ_M⌋)")
    axes.set_yscale("log")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("P(mission not reached by t)")
    axes.set_title("Theorem 1 on the worst-case chain")
    axes.legend()
    figure.tight_layout()
    return _save(plt, figure, path, dpi=120, key="")


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ConfigError("--plot", "", "matplotlib installed (pip install 'robostack[plot]')") from None
    return plt


def _save(plt: Any, figure: Any, path: str | Path, *, dpi: int = 110, key: str = "--plot") -> str:
    """``figure`` written to ``path`` and closed; a path that cannot be written is the user's mistake."""
    try:
        figure.savefig(path, dpi=dpi)
    except OSError as error:
        raise ConfigError(str(path), key, f"a writable path for the plot ({error.strerror})") from None
    except ValueError as error:  # matplotlib: "Format 'x' is not supported (supported formats: ...)"
        raise ConfigError(str(path), key, f"a file name matplotlib can write ({error})") from None
    finally:
        plt.close(figure)
    return str(path)


def _plot_log(
    folder: str,
    measured: Any,
    quantile: float,
    report: dict[str, Any],
    bound: tuple[Sequence[float], Sequence[float]] | None,
) -> list[str]:
    """durations.png, timeline.png and survival.png in ``folder`` (made if missing); their paths."""
    plt = _pyplot()
    out = Path(folder)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(
            folder, "--plot", "a directory for the plots", error.strerror or str(error)
        ) from None
    timed = [(name, counts) for name, counts in sorted(measured.counts.items()) if counts.durations]
    columns = 3
    rows = max(1, math.ceil(len(timed) / columns))
    figure, axes = plt.subplots(rows, columns, figsize=(4 * columns, 2.6 * rows), squeeze=False)
    for index, panel in enumerate(axes.flat):
        if index >= len(timed):
            panel.axis("off")
            continue
        name, counts = timed[index]
        panel.hist(counts.durations, bins=min(30, max(5, len(counts.durations) // 3)))
        theta = counts.theta(quantile)
        panel.axvline(theta, color="black", linestyle="--", label=f"Θ = {theta:.2f} s (q{quantile:g})")
        panel.set_title(f"{name}: {counts.successes}/{counts.decided} succeeded", fontsize=9)
        panel.set_xlabel("s to the hand-over", fontsize=8)
        panel.legend(fontsize=7)
    figure.suptitle("Success durations per EA")
    figure.tight_layout()
    paths = [
        _save(plt, figure, out / "durations.png"),
        _plot_survival(plt, out / "survival.png", measured, report, bound),
    ]
    order = list(measured.orderings.get("running", ()))
    team = measured.teams[0]
    robots = [  # the robots that played the running ordering (the keeper plays its own)
        (agent, steps)
        for agent, steps in measured.steps.items()
        if agent.startswith(f"{team} robot ") and any(step.ordering == "running" for step in steps)
    ]
    if not robots:
        paths.append(_fact(plt, out / "timeline.png", f"{team}: no robot played the running ordering"))
        return paths
    figure, axes = plt.subplots(
        len(robots), 1, figsize=(11, 1.8 + 1.6 * len(robots)), squeeze=False, sharex=True
    )
    for panel, (agent, steps) in zip(axes.flat, robots, strict=True):
        running = [step for step in steps if step.ordering == "running" and step.active in order]
        panel.scatter(
            [step.t for step in running], [order.index(step.active) for step in running], s=2, label="applied"
        )
        broken = [step for step in running if step.postcondition and not step.mission]
        panel.scatter(
            [step.t for step in broken],
            [order.index(step.active) for step in broken],
            s=6,
            color="red",
            label="ψ held, no higher φ",
        )
        panel.set_yticks(range(len(order)), order, fontsize=7)
        panel.set_title(agent, fontsize=9)
        panel.legend(fontsize=7, loc="upper right")
    axes.flat[-1].set_xlabel("t [s] (running play only)")
    figure.tight_layout()
    paths.append(_save(plt, figure, out / "timeline.png"))
    return paths


def _fact(plt: Any, path: Path, text: str) -> str:
    """A plot with nothing to draw but the fact ``text``, saved at ``path``."""
    figure, panel = plt.subplots(figsize=(6, 1.5))
    panel.axis("off")
    panel.text(0.5, 0.5, text, ha="center", va="center")
    return _save(plt, figure, path)


def _plot_survival(
    plt: Any,
    path: Path,
    measured: Any,
    report: dict[str, Any],
    bound: tuple[Sequence[float], Sequence[float]] | None,
) -> str:
    """The Kaplan–Meier curve of the time to our goal from possession starts, against both bounds from the
    measured ``bound`` = (p̂, Θ) of the running ordering (``None``: not measured)."""
    from robostack.core.estimate import kaplan_meier

    to_goal = measured.to_goal
    if not to_goal.times:  # a flat line at 1 would look like a measurement
        return _fact(plt, path, "no possession start in running play: no time to our goal")
    event_times, values = kaplan_meier(to_goal.times, to_goal.observed)
    horizon = max([*to_goal.times, *(float(t) for t in report["measured_survival_at"])], default=1.0) or 1.0
    figure, axes = plt.subplots(figsize=(7, 4.5))
    axes.step(
        [0.0, *event_times, horizon],
        [1.0, *values, values[-1] if values else 1.0],
        where="post",
        label=f"measured ({len(to_goal.times)} possession starts, {sum(to_goal.observed)} to a goal)",
    )
    if bound is not None:
        p, theta = bound
        grid = [float(t) for t in np.linspace(0.0, horizon, 400)]
        axes.plot(grid, [analysis.asymptotic_bound(p, theta, t) for t in grid], label="r^(t/Θ_M)")
        axes.plot(grid, [analysis.finite_bound(p, theta, t) for t in grid], label="min(1, C r^⌊t/Θ_M⌋)")
    else:
        axes.text(0.5, 0.5, "no bound: r or a Θ not measured", transform=axes.transAxes, ha="center")
    axes.set_ylim(0.0, 1.05)
    axes.set_xlabel("t [s] of running play from a possession start")
    axes.set_ylabel("P(no goal of ours by t)")
    axes.set_title(f"Time to the mission against Theorem 1 (rule {report['rule']})")
    axes.legend(fontsize=8)
    figure.tight_layout()
    return _save(plt, figure, path)


def _probability_level(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(f"expected a level in (0, 1), got {text!r}")
    return value


def _write_p_file(
    path: str, names: Sequence[str], rows: dict[str, dict[str, Any]], args: argparse.Namespace
) -> None:
    """``name = p̂`` lines for ``names`` (the running ordering's EAs: the plans' chain), as ``plan merge
    --p-file`` reads them: each measured lower bound by ``--rule`` (``rows``: name -> that rule's outcome row),
    rounded down to 6 digits (never above the bound); an EA without a positive bound as a comment saying why
    (``plan merge`` then says it has none); Θ beside."""
    confidence, quantile, files = args.confidence, args.quantile, args.files
    lines = [
        f"# p̂ measured by robostack analyze log (rule {args.rule}): one-sided {confidence:g} Clopper-Pearson lower",
        f"# bounds, Θ the {quantile:g} quantile of the durations; from {', '.join(files)}",
    ]
    for name in names:
        row = rows.get(name)
        if row is None or row["p_hat"] is None:
            lines.append(f"# {name}: no outcome measured (never applied, or every activation censored)")
            continue
        tally = f"{row['successes']}/{row['successes'] + row['failures']}"
        theta = "" if row["theta_s"] is None else f", Θ {row['theta_s']:.3g} s"
        bound = math.floor(row["p_hat"] * 1e6) / 1e6
        if bound <= 0.0:
            lines.append(f"# {name}: {tally} succeeded, a bound of 0 (not a p̂ in (0, 1]){theta}")
        else:
            lines.append(f"{name} = {bound}  # {tally} succeeded, point {row['p_hat_point']:.3g}{theta}")
    try:
        with open(path, "w", encoding="utf-8") as out:
            out.write("\n".join(lines) + "\n")
    except OSError as error:
        raise ConfigError(
            path, "--p-file-out", "a file that can be written", error.strerror or str(error)
        ) from None


def _outcome_row(outcomes: Any, confidence: float, quantile: float) -> dict[str, Any]:
    """One rule's outcomes of an EA as the report has them."""
    return {
        "successes": outcomes.successes,
        "failures": outcomes.failures,
        "p_hat": outcomes.p_hat(confidence),
        "p_hat_point": outcomes.p_hat_point(),
        "theta_s": outcomes.theta(quantile),
    }


def _time_to_mission(
    measured: Any, p: Sequence[float] | None, theta: Sequence[float] | None, times: Sequence[float] | None
) -> dict[str, Any]:
    """The measured survival P(no goal of ours by t) from possession starts (Kaplan–Meier over the censored
    samples) next to Theorem 1's two bounds from the measured p̂ and Θ, at ``times`` (default: round steps from
    0 up to the longest sample, never past it: there the curve is only its last value carried on). Without a
    sample there is no survival to report, at any time: no times at all."""
    from robostack.core.estimate import kaplan_meier, survival_at

    to_goal = measured.to_goal
    curve = kaplan_meier(to_goal.times, to_goal.observed)
    longest = max(to_goal.times, default=0.0)
    if not to_goal.times:
        grid: list[float] = []
    elif times is not None:
        grid = list(times)
    else:
        grid = [t for t in _round_grid(longest, steps=10) if t <= longest] if longest > 0.0 else [0.0]

    def at(bound: Callable[[Sequence[float], Sequence[float], float], float]) -> dict[str, float] | None:
        return None if p is None or theta is None else {f"{t:g}": bound(p, theta, t) for t in grid}

    return {
        "possession_starts": len(to_goal.times),
        "goals": to_goal.goals,
        "goals_after_a_start": sum(to_goal.observed),
        "theta_max_s": None if theta is None else max(theta),
        "measured_survival_at": {f"{t:g}": survival_at(curve, t) for t in grid},
        "finite_bound_at": at(analysis.finite_bound),
        "asymptotic_bound_at": at(analysis.asymptotic_bound),
    }


def _violations(
    measured: Any,
) -> tuple[dict[str, int], dict[str, dict[str, int]], dict[str, list[dict[str, object]]]]:
    """Theorem 1's counterexamples: per EA the ticks its ψ held with no higher φ nor the mission, the same per
    ordering, and the first three of each EA (to open in Foxglove)."""
    violations: dict[str, int] = {}
    by_ordering: dict[str, dict[str, int]] = {}
    first: dict[str, list[dict[str, object]]] = {}
    for name, counts in sorted(measured.counts.items()):
        if not counts.violations:
            continue
        violations[name] = len(counts.violations)
        first[name] = [{"t": t, "agent": str(agent), "ordering": o} for t, agent, o in counts.violations[:3]]
        for _, _, ordering in counts.violations:
            table = by_ordering.setdefault(ordering, {})
            table[name] = table.get(name, 0) + 1
    return violations, by_ordering, first


def _log(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from robostack.core.estimate import PROGRESS, PSI, chain
    from robostack.replay.measure import measure

    if args.t is not None and any(not (math.isfinite(value) and value >= 0.0) for value in args.t):
        parser.error("--t: expected times >= 0 s")
    if args.p_file_out is not None:
        _not_an_input(parser, args.files, "--p-file-out", args.p_file_out)
    for name in LOG_PLOTS if args.plot is not None else ():
        _not_an_input(parser, args.files, "--plot", os.path.join(args.plot, name))
        if args.p_file_out is not None and os.path.abspath(args.p_file_out) == os.path.abspath(
            os.path.join(args.plot, name)
        ):
            parser.error(f"--p-file-out: expected a file other than --plot's {name}, got {args.p_file_out}")
    measured = measure(args.files, team=args.team)
    confidence, quantile, rule = args.confidence, args.quantile, args.rule
    actions = {}
    for name in sorted(measured.counts, key=lambda name: (-measured.counts[name].activations, name)):
        counts = measured.counts[name]
        actions[name] = {
            "activations": counts.activations,
            **_outcome_row(counts.outcomes(PSI), confidence, quantile),
            "censored": counts.censored,
            "judged_by_order": counts.by_order,
            PROGRESS: _outcome_row(counts.outcomes(PROGRESS), confidence, quantile),
        }
    chosen = {name: row if rule == PSI else row[PROGRESS] for name, row in actions.items()}
    running = measured.orderings.get("running", ())
    chains = {each: chain(measured.counts, running, confidence, each) for each in (PSI, PROGRESS)}
    rates = {each: None if values is None else analysis.rate(values) for each, values in chains.items()}
    p = chains[rule]
    thetas = [chosen[name]["theta_s"] for name in running] if p is not None else None
    theta = thetas if thetas is not None and None not in thetas else None
    violations, by_ordering, first = _violations(measured)
    report = {
        "files": list(args.files),
        "teams": list(measured.teams),
        "skipped": [{"team": where, "why": why} for where, why in measured.skipped],
        "robot_ticks": measured.robot_ticks,
        "confidence": confidence,
        "theta_quantile": quantile,
        "rule": rule,
        "actions": actions,
        "running_order": list(running),
        "r": rates[rule],
        "r_by_rule": rates,
        **_time_to_mission(measured, p, theta, args.t),
        "violations": violations,
        "violations_by_ordering": dict(sorted(by_ordering.items())),
        "violations_first": first,
    }
    if args.p_file_out is not None:
        _write_p_file(args.p_file_out, running, chosen, args)
        report["p_file_out"] = args.p_file_out
    if args.plot is not None:
        bound = None if p is None or theta is None else (p, theta)
        report["plots"] = _plot_log(args.plot, measured, quantile, report, bound)
    if args.json:
        print_json(report)
    else:
        _print_log(report, measured, args)
    return 0


def _print_log(report: dict[str, Any], measured: Any, args: argparse.Namespace) -> None:
    """``analyze log``'s text: the table of EAs, r by each rule, the time to the mission, the counterexamples."""
    from robostack.core.estimate import PROGRESS

    rule, confidence, quantile = args.rule, args.confidence, args.quantile
    actions, rates = report["actions"], report["r_by_rule"]
    violations, by_ordering, first = (
        report["violations"],
        report["violations_by_ordering"],
        report["violations_first"],
    )
    if args.p_file_out is not None:
        print(f"wrote the measured p̂ ({rule}) to {args.p_file_out} (robostack plan merge --p-file reads it)")
    print(
        f"{len(measured.teams)} order-based team(s), {measured.robot_ticks} robot-ticks: {', '.join(measured.teams)}"
    )
    for where, why in measured.skipped:
        print(f"{where}: skipped, {why}")
    rows = []
    for name, row in actions.items():
        up = row[PROGRESS]
        rows.append(
            [
                name,
                row["activations"],
                row["successes"],
                row["failures"],
                row["censored"],
                _fixed(row["p_hat_point"], 3),
                _fixed(row["p_hat"], 3),
                _fixed(row["theta_s"], 2),
                f"{up['successes']}/{up['successes'] + up['failures']}",
                _fixed(up["p_hat"], 3),
                violations.get(name, 0),
            ]
        )
    header = ["EA", "activations", "successes", "failures", "censored", "p̂ point", f"p̂ ≥ ({confidence:g})"]
    print_table(rows, [*header, f"Θ s (q{quantile:g})", "up", "p̂ ≥ up", "ψ without higher φ"])
    by_order = sum(counts.by_order for counts in measured.counts.values())
    if by_order:
        print(
            f"{by_order} outcomes judged by the ordering (up: success): the recording has no ψ at the hand-over"
        )
    for each, value in rates.items():
        if value is None:
            print(
                f"r ({each}): not measured (an EA of the running ordering has no outcome or a p̂ bound of 0)"
            )
        else:
            print(f"r ({each}, running ordering, measured p̂ bounds): {value:.6g} (1 − r = {1.0 - value:.3g})")
    _print_time_to_mission(report, rule)
    for name, examples in first.items():
        where = ", ".join(
            f"{ordering} {table[name]}" for ordering, table in by_ordering.items() if name in table
        )
        shown = ", ".join(f"t = {example['t']:.2f} s {example['agent']}" for example in examples)
        print(
            f"{name}: ψ held with no higher φ nor the mission {violations[name]} times ({where}); first {shown}"
        )


def _fixed(value: float | None, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _print_time_to_mission(report: dict[str, Any], rule: str) -> None:
    if not report["possession_starts"]:
        print(
            f"time to our goal in running play: no samples (no possession start in running play; "
            f"{report['goals']} goals in all), so no survival to set against the bounds"
        )
        return
    print(
        f"time to our goal in running play from {report['possession_starts']} possession starts "
        f"({report['goals_after_a_start']} reached a goal; {report['goals']} goals in all):"
    )
    finite, asymptotic = report["finite_bound_at"], report["asymptotic_bound_at"]
    rows = [
        [
            t,
            f"{survival:.3f}",
            "-" if asymptotic is None else f"{asymptotic[t]:.3g}",
            "-" if finite is None else f"{finite[t]:.3g}",
        ]
        for t, survival in report["measured_survival_at"].items()
    ]
    print_table(rows, ["t [s]", "measured P(no goal by t)", "r^(t/Θ_M)", "min(1, C r^⌊t/Θ_M⌋)"])
    if finite is None:
        print(f"  no bound: r or a Θ of the running ordering is not measured (rule {rule})")
    else:
        above = [t for t, survival in report["measured_survival_at"].items() if survival > finite[t]]
        verdict = (
            "holds at every t" if not above else f"is below the measured survival at t = {', '.join(above)} s"
        )
        print(f"  the finite bound ({rule}, Θ_M = {report['theta_max_s']:.3g} s) {verdict}")


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    bound = commands.add_parser("bound", help="r, C and both bounds on P(mission not reached by t)")
    _chain_arguments(bound)
    bound.add_argument("--t", type=float, required=True, help="time in seconds")
    bound.set_defaults(run=_bound, parser=bound)

    complexity = commands.add_parser("complexity", help="coding complexity in bits (Section 3)")
    complexity.add_argument("--actions", type=int, required=True, help="number of EAs, L")
    complexity.add_argument("--state-bits", type=int, required=True, help="bits of state, N₁")
    complexity.add_argument("--json", action="store_true", help="print JSON instead of a table")
    complexity.set_defaults(run=_complexity, parser=complexity)

    simulate = commands.add_parser("simulate", help="Monte-Carlo of the worst-case chain against both bounds")
    _chain_arguments(simulate)
    simulate.add_argument("--trials", type=int, default=10_000, help="number of runs (default 10000)")
    simulate.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    simulate.add_argument(
        "--t",
        type=float_list,
        help="times to report (default: 11 in round steps up to the 99th percentile)",
    )
    simulate.add_argument(
        "--max-symbols", type=int, default=1_000_000, help="censor runs longer than this (default 1e6)"
    )
    simulate.add_argument("--plot", metavar="PNG", help="also draw survival and bounds (needs matplotlib)")
    simulate.set_defaults(run=_simulate, parser=simulate)

    log = commands.add_parser(
        "log",
        help="p̂ and Θ of every EA measured from recordings, and Theorem 1's hypothesis checked on them",
        description="Read the order-based teams' /decisions of each FILE: per EA its activations, their "
        "outcomes (success: its ψ held when it stopped being applied, or the mission did — the paper's eq. 2; "
        "failure: otherwise; censored: the game phase changed the ordering, or the record ended; a recording "
        "without ψ at the hand-over is judged by the ordering, up or down), p̂ as a point estimate and a one-sided "
        "Clopper-Pearson lower bound, Θ as a high quantile of the durations (--rule psi: the successes'; "
        "--rule progress: every decided activation's, failures included); r of the running "
        "ordering from the bounds; and every tick where an EA's ψ held while no higher EA's φ nor the mission "
        "did (Theorem 1's hypothesis broken), with times to open in Foxglove.",
    )
    log.add_argument("files", nargs="+", metavar="FILE.mcap", help="recordings (robostack sim/run --record)")
    log.add_argument("--team", help="only this team of each file: yellow, blue, or team (the field daemon's)")
    log.add_argument(
        "--confidence", type=_probability_level, default=0.95, help="level of p̂'s lower bound (default 0.95)"
    )
    log.add_argument(
        "--quantile",
        type=_probability_level,
        default=0.95,
        help="quantile of the durations for Θ (default 0.95)",
    )
    log.add_argument(
        "--rule",
        choices=("psi", "progress"),
        default="psi",
        help="which outcome r, the bounds and --p-file-out use: psi (the paper's eq. 2: ψ reached; default) or "
        "progress (a higher EA or the mission next: what Theorem 1's proof dominates)",
    )
    log.add_argument(
        "--t",
        type=float_list,
        help="times to report the survival and the bounds at (default: round steps from 0 up to the longest "
        "sample, not past it)",
    )
    log.add_argument(
        "--p-file-out",
        metavar="PHAT.toml",
        help="write the running ordering's measured p̂ (lower bounds) as `plan merge --p-file` reads them, "
        "Θ in comments",
    )
    log.add_argument(
        "--plot",
        metavar="DIR",
        help="draw PNGs into DIR: each EA's success durations with its Θ by the psi rule (durations.png), the "
        "first team's decision timeline per robot in running play, Theorem 1's counterexamples marked "
        "(timeline.png), and the measured time to our goal against both bounds (survival.png)",
    )
    log.add_argument("--json", action="store_true", help="print JSON instead of a table")
    log.set_defaults(run=_log, parser=log)

    args = parser.parse_args(argv)
    code: int = args.run(args, args.parser)
    return code
