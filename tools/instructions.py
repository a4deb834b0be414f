"""Instruction counts under callgrind: the speed figures that do not drift with the machine's load (issue 12).

    python -m tools.instructions tick                 # one 11v11 tick of yellow's pipeline (bench_tick's inputs)
    python -m tools.instructions match --match 2v2    # a whole in-process match, per simulated second

``make bench`` times on the wall clock, which another session's work on a shared machine moves by tens of per
cent; an instruction count moves by about 1 % between runs of the same commit. Each figure is the difference
of two runs that differ only in how long they go on (ticks 100–300 of the tick's inputs; a match of ``--long``
minus ``--short`` sim seconds), so start-up and imports cancel out.

- ``tick``: bench_tick's inputs (``tools.benchmarks.bench_tick._inputs``: yellow's pipeline 8 s into an 11v11,
  order-based against the baseline, and 600 camera frames of the next 6 s) are made once without valgrind and
  pickled (the order-based team's EAs hold lambdas, so the team is rebuilt on the other side with its state);
  under callgrind a process loads them and runs the vision, Referee and ``TeamPipeline.tick`` of N frames
  (no link).
- ``match``: ``robostack sim --match M --seed 1 --yellow order --blue baseline`` for two durations.

Needs valgrind (``callgrind``) on the PATH; ``PYTHONHASHSEED=0`` for both runs. Slow: about a minute a figure.

An instruction is not a unit of time across kinds of code: a Cython build of the hot modules ran 8–12 % fewer
instructions and took 8–14 % longer (docs/decisions.md, "Compiled hot modules with Cython"). Compare Python
with Python here; a change of kind (compiled code, another interpreter) is measured on the wall clock.
"""

from __future__ import annotations

import argparse
import io
import os
import pickle
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robostack.pipeline import TeamPipeline
    from tools.benchmarks.bench_tick import Step

TICKS = (100, 300)
_TEAMS = ("--seed", "1", "--yellow", "order", "--blue", "baseline")


def _instructions(command: list[str], work: Path) -> int:
    """The instructions ``command`` executed under callgrind (the ``summary:`` line of its output file)."""
    out = work / f"callgrind.{len(list(work.iterdir()))}"
    environment = {**os.environ, "PYTHONHASHSEED": "0"}
    subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *command],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=environment,
    )
    for line in out.read_text().splitlines():
        if line.startswith("summary:"):
            return int(line.split()[1])
    raise RuntimeError(f"{out}: no summary line")


class _TeamOut(pickle.Pickler):
    """Pickles a pipeline with its team left out: the order-based team's EAs hold lambdas."""

    def __init__(self, file: io.BytesIO, team: object) -> None:
        super().__init__(file)
        self.team = team

    def persistent_id(self, obj: object) -> str | None:
        return "team" if obj is self.team else None


class _TeamIn(pickle.Unpickler):
    """Unpickles such a pipeline with ``team`` in the team's place."""

    def __init__(self, file: io.BytesIO, team: object) -> None:
        super().__init__(file)
        self.team = team

    def persistent_load(self, pid: object) -> object:
        return self.team


def _tick_inputs(path: Path) -> None:
    """bench_tick's inputs, pickled to ``path``."""
    from tools.benchmarks import bench_tick

    dump(*bench_tick._inputs(), path)


def dump(template: TeamPipeline, steps: list[Step], path: Path) -> None:
    """An order-based pipeline and its frames, pickled: the team's state, then the rest without the team."""
    from robostack.soccer.ordered import OrderedTeam

    team = template.team
    if not isinstance(team, OrderedTeam):
        raise TypeError(f"an order-based pipeline expected, got a {type(team).__name__}")
    stream = io.BytesIO()
    pickle.dump((team._since, team._score), stream)
    _TeamOut(stream, team).dump((template, steps))
    path.write_bytes(stream.getvalue())


def load(path: Path) -> tuple[TeamPipeline, list[Step]]:
    """What :func:`dump` wrote, with a new order-based team (the paper's ordering) in the team's state."""
    from robostack.soccer.ordered import OrderedTeam

    stream = io.BytesIO(path.read_bytes())
    team = OrderedTeam()
    team._since, team._score = pickle.load(stream)
    pipeline, steps = _TeamIn(stream, team).load()
    return pipeline, steps


def _tick_run(path: Path, count: int) -> None:
    """The first ``count`` frames of the pickled inputs through the pipeline."""
    import logging

    logging.getLogger("robostack").setLevel(logging.ERROR)
    pipeline, steps = load(path)
    for t, referee, frame in steps[:count]:
        for datagram in referee:
            pipeline.referee(datagram, t)
        pipeline.vision(frame, t)
        pipeline.tick(t)


def _tick(work: Path) -> str:
    inputs = work / "inputs.pkl"
    subprocess.run([sys.executable, "-m", "tools.instructions", "_tick-inputs", str(inputs)], check=True)
    short, long = (
        _instructions([sys.executable, "-m", "tools.instructions", "_tick-run", str(inputs), str(n)], work)
        for n in TICKS
    )
    return f"{(long - short) / (TICKS[1] - TICKS[0]) / 1e6:.3f} M instructions per 11v11 tick (ticks 100-300)"


def _match(work: Path, match: str, short: float, long: float) -> str:
    robostack = str(Path(sys.executable).with_name("robostack"))
    counts = [
        _instructions(
            [robostack, "sim", "--match", match, "--duration", f"{duration:g}", *_TEAMS],
            work,
        )
        for duration in (short, long)
    ]
    per_second = (counts[1] - counts[0]) / (long - short)
    return f"{per_second / 1e6:.0f} M instructions per sim second of {match} ({short:g} s to {long:g} s)"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.instructions", description=__doc__.split("\n\n")[0]
    )
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("tick", help="one 11v11 tick of yellow's pipeline")
    match = commands.add_parser("match", help="a whole match, per sim second")
    match.add_argument("--match", default="2v2", help="2v2, 5v5, 6v6 or 11v11 (default 2v2)")
    match.add_argument("--short", type=float, default=2.0, help="sim s of the first run (default 2)")
    match.add_argument("--long", type=float, default=6.0, help="sim s of the second run (default 6)")
    inputs = commands.add_parser("_tick-inputs")
    inputs.add_argument("path", type=Path)
    run = commands.add_parser("_tick-run")
    run.add_argument("path", type=Path)
    run.add_argument("count", type=int)
    args = parser.parse_args(argv)
    if args.command == "_tick-inputs":
        _tick_inputs(args.path)
        return 0
    if args.command == "_tick-run":
        _tick_run(args.path, args.count)
        return 0
    if shutil.which("valgrind") is None:
        print("python -m tools.instructions: needs valgrind (callgrind) on the PATH", file=sys.stderr)
        return 2
    if args.command == "match" and not 0 <= args.short < args.long:
        print(f"--short {args.short:g} and --long {args.long:g}: expected 0 <= short < long", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="robostack-instructions-") as directory:
        work = Path(directory)
        report = _tick(work) if args.command == "tick" else _match(work, args.match, args.short, args.long)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
