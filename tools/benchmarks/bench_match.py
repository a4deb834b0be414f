"""Whole in-process matches (shared/DESIGN.md §5): two stacks, their radios and the simulated field.

Subject: one second of a 2v2 and of an 11v11 match with everything in the loop — the realistic cameras, game
controller, both teams' decode, tracker, game state, baseline team, safety, radio codec, pair:// link, base
station and firmware. Reference: the same second of the bare pymunk world of the same match, the same robots and
no commands (physics only), so the ratio is what the stack and the sim's sensors cost on top of the physics. The
real-time factors are 1 s / median (``build/bench.json``'s summary: ``sim_2v2_realtime_factor``,
``sim_2v2_physics_realtime_factor``, ``sim_11v11_realtime_factor``); ``extra`` gives the subject's factor over
its first second (kick-off: the robots still stand).

The vision rows (``match_2v2_shared_vision``, ``match_11v11_shared_vision``) time the same match twice, side by
side: with the two stacks sharing one decode and one tracker (``InProcessMatch``'s default) and with one each
(``share_vision=False``); both play the same game, so the ratio is what the sharing saves.
"""

from __future__ import annotations

import time

from sim.runner import MATCHES, InProcessMatch, MatchOptions, SimulatedField
from tools.benchmarks.harness import Comparison


def _match(name: str) -> Comparison:
    options = MatchOptions(MATCHES[name], duration_s=3600.0, seed=1)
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
    return Comparison(
        f"{name} match, 1 s of sim time",
        "whole stack + sim (InProcessMatch)",
        one_second_of_match,
        "the bare world (physics only)",
        one_second_of_physics,
        unit="sim second",
        extra={"realtime_factor_first_second": round(factor, 2)},
        key=f"match_{name}",
    )


def _shared_vision(name: str) -> Comparison:
    options = MatchOptions(MATCHES[name], duration_s=3600.0, seed=1)
    shared, alone = InProcessMatch(options), InProcessMatch(options, share_vision=False)
    ticks = options.control_hz

    def second(match: InProcessMatch) -> None:
        for _ in range(ticks):
            match.step()

    return Comparison(
        f"{name} match, 1 s of sim time, vision",
        "one decode and tracker for both stacks",
        lambda: second(shared),
        "one each (share_vision=False)",
        lambda: second(alone),
        unit="sim second",
        key=f"match_{name}_shared_vision",
    )


def comparisons() -> list[Comparison]:
    return [
        _match("2v2"),
        _match("11v11"),
        _shared_vision("2v2"),
        _shared_vision("11v11"),
    ]
