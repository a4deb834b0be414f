"""The symbol sequence s(k) of the proof of Theorem 1, read off a trace of decisions.

The proof does not look at time directly. It cuts the run into *symbols*: a new symbol starts whenever the
active EA switches, and also when the active EA has run its nominal duration Θ without switching. So every
symbol lasts at most Θ_i ≤ Θ_M, and after ⌊t / Θ_M⌋ symbols at least t seconds have passed; the chain bound on
symbols becomes a bound in time. The log analysis uses the same cut to estimate p̂ and Θ from recordings.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Literal

EndReason = Literal["switch", "timeout", "mission", "end"]


@dataclass(frozen=True)
class Symbol:
    """One symbol s(k): EA ``action`` active from ``start`` to ``end`` (seconds).

    ``reason`` says why it ended: ``switch`` (another EA took over), ``timeout`` (it ran Θ without switching;
    the next symbol is the same EA), ``mission`` (φ* came to hold), ``end`` (the trace ended: censored).
    """

    action: str
    start: float
    end: float
    reason: EndReason

    @property
    def duration(self) -> float:
        return self.end - self.start


def symbol_sequence(
    trace: Iterable[tuple[float, str | None]], durations: Mapping[str, float]
) -> list[Symbol]:
    """Cut a trace of ``(time, active EA name)`` into symbols; ``None`` as the name means the mission holds.

    Each entry says which EA Algorithm 1 applied at that tick. A timeout symbol is cut exactly at
    ``start + Θ`` (not at the next tick), so no symbol ever lasts longer than its Θ, even across a gap in
    the trace. After a mission entry, a later entry with an EA starts a new run (several episodes in one trace).

    Raises:
        ValueError: a time is not finite or goes backwards, or an EA has no nominal duration.
    """
    symbols: list[Symbol] = []
    current: str | None = None
    start = 0.0
    last_time = -math.inf
    for time, active in trace:
        if not math.isfinite(time):
            raise ValueError(f"trace: expected finite times, got {time!r}")
        if time < last_time:
            raise ValueError(f"trace: time goes backwards from {last_time} to {time}")
        last_time = time
        if active is not None and active not in durations:
            raise ValueError(f"trace: no nominal duration for {active!r}")
        if current is not None:
            start = _cut_timeouts(symbols, current, start, time, durations[current])
            if active != current:
                symbols.append(Symbol(current, start, time, "switch" if active is not None else "mission"))
        if active is not None and active != current:
            start = time
        current = active
    if current is not None:
        symbols.append(Symbol(current, start, last_time, "end"))
    return symbols


def _cut_timeouts(symbols: list[Symbol], action: str, start: float, now: float, theta: float) -> float:
    """Append a timeout symbol for every full Θ the EA ran before ``now``; return the open symbol's start."""
    while now - start > theta:
        symbols.append(Symbol(action, start, start + theta, "timeout"))
        start += theta
    return start
