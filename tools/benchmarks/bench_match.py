"""A whole in-process match (shared/DESIGN.md §5): two stacks, their radios and the simulated field.

Subject: one second of a 2v2 match with everything in the loop — cameras, game controller, both teams'
decode, tracker, game state, baseline team, safety, radio codec, pair:// link, base station and firmware.
Reference: the same second of the bare pymunk world with the same robots and no commands (physics only),
so the ratio is what the stack and the sim's sensors cost on top of the physics. ``extra`` gives the real-time
factor of the subject.
"""

from __future__ import annotations

import time

from sim.runner import MATCHES, InProcessMatch, MatchOptions, SimulatedField
from tools.benchmarks.harness import Comparison


def comparisons() -> list[Comparison]:
    options = MatchOptions(MATCHES["2v2"], duration_s=3600.0, seed=1)
    match = InProcessMatch(options)  # lives for the whole benchmark run; the process ends after it
    field = SimulatedField(options)
    ticks = options.control_hz

    def one_second_of_match() -> None:
        for _ in range(ticks):
            match.step()

    def one_second_of_physics() -> None:
        field.world.step(1.0)

    start = time.perf_counter()
    one_second_of_match()
    factor = 1.0 / (time.perf_counter() - start)
    return [
        Comparison(
            "2v2 match, 1 s of sim time",
            "whole stack + sim (InProcessMatch)",
            one_second_of_match,
            "the bare world (physics only)",
            one_second_of_physics,
            unit="sim second",
            extra={"realtime_factor_first_second": round(factor, 2)},
        )
    ]
