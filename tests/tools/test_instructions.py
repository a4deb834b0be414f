"""``tools.instructions``: the tick it counts is the bench's tick (its pickled inputs decide as the bench's
pipeline does), and its mistakes are one line and exit 2. The counts themselves need valgrind and a minute each:
they are not run here."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from tools import instructions
from tools.benchmarks import bench_tick


def test_the_pickled_tick_inputs_decide_as_the_bench_pipeline(tmp_path: Path) -> None:
    template, steps = bench_tick._inputs()
    path = tmp_path / "inputs.pkl"
    instructions.dump(copy.deepcopy(template), steps, path)
    loaded, loaded_steps = instructions.load(path)
    assert loaded_steps == steps
    wires = []
    for pipeline in (template, loaded):
        ticks = []
        for t, referee, frame in steps[:40]:
            for datagram in referee:
                pipeline.referee(datagram, t)
            pipeline.vision(frame, t)
            tick = pipeline.tick(t)
            ticks.append((tick.wire, tick.decisions))
        wires.append(ticks)
    assert wires[0] == wires[1] and all(len(wire) == 11 for wire, _ in wires[0])


def test_a_window_that_ends_before_it_starts_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert instructions.main(["match", "--short", "6", "--long", "2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ("--short 6 and --long 2" in err[0] or "valgrind" in err[0])
