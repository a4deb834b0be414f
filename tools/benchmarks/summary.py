"""``build/bench.json``'s ``"summary"``: issue 12's figures under stable keys, each beside its target.

Every figure is read from one detailed row of the same run, found by the row's stable ``key``
(:attr:`tools.benchmarks.harness.Comparison.key`), never by its name. A figure is ``{"value", "target",
"reference", "met"}``: ``target`` a short text (``"<= 500"``, ``">= 50"``; ``None`` when the figure is only
reported), ``reference`` what it was compared with in the same run (``{"what", "value"}``, with the row's
``"ratio"`` when the reference was timed alternately with the subject; or ``None``),
``met`` ``True`` or ``False`` against the target, ``None`` when there is no target or no value; the serve
figure adds a ``"detail"`` (its late frames, on which ``met`` depends too). A figure whose
row did not run (``--only``) or could not be measured has ``value`` ``None`` and a ``"reason"``.

Ratios are the figures to trust on a shared machine: subject and reference are timed alternately in the same
minute, so the machine's load falls on both; the medians and the factors drift with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tools.benchmarks.harness import Result

US = 1e6
TRUST_NOTE = (
    "Ratios are the figures to trust on this shared machine (subject and reference timed alternately, in the "
    "same minute); medians and real-time factors drift with the load."
)

Reference = Callable[[Result, Mapping[str, float | None]], dict[str, Any] | None]
"""What a figure was compared with in the same run, from its row and every figure's value."""


@dataclass(frozen=True)
class Figure:
    """How one summary key is read: from which row, which number, against what."""

    key: str
    row: str
    """The ``Result.key`` of the row the value comes from."""
    value: Callable[[Result], float | None]
    target: str | None = None
    met: Callable[[float, Mapping[str, float | None]], bool] | None = None
    """Whether ``value`` meets the target, given every figure's value (one target names another key)."""
    reference: Reference | None = None
    detail: tuple[str, ...] = ()
    """Names in the row's ``extra`` copied into the entry's ``"detail"`` (what else ``met`` depends on)."""


def _us(result: Result) -> float:
    return result.median_s * US


def _ratio(result: Result) -> float | None:
    return result.ratio


def _factor(result: Result) -> float:
    """Sim seconds per wall second of the subject (a row timed per sim second)."""
    return 1.0 / result.median_s


def _extra(name: str) -> Callable[[Result], float | None]:
    def read(result: Result) -> float | None:
        value = (result.extra or {}).get(name)
        return None if value is None else float(value)

    return read


def _reference_factor(result: Result) -> float | None:
    """Sim seconds per wall second of the reference (a row timed per sim second: the bare physics, the match
    in one process)."""
    return None if result.reference_median_s is None else 1.0 / result.reference_median_s


def _reference_us(result: Result) -> float | None:
    return None if result.reference_median_s is None else result.reference_median_s * US


def _field_alone(result: Result) -> float:
    """The real-time factor of a row timed per control period (10 ms at 100 Hz)."""
    return 0.01 / result.median_s


def _reference(read: Callable[[Result], float | None], what: str | None = None, unit: str = "") -> Reference:
    """``what`` and its value; by default the row's own reference, as the harness names it, in ``unit``, with
    the row's ratio (reference / subject, timed alternately: the figure to trust on a shared machine)."""

    def reference(result: Result, figures: Mapping[str, float | None]) -> dict[str, Any]:
        if what is not None:
            return {"what": what, "value": read(result)}
        ratio = None if result.ratio is None else round(result.ratio, 4)
        return {"what": f"{result.reference} ({unit})", "value": read(result), "ratio": ratio}

    return reference


def _recording_pct(result: Result) -> float | None:
    return None if not result.ratio else 100.0 / result.ratio


def _sim_2v2_met(value: float, figures: Mapping[str, float | None]) -> bool:
    physics = figures.get("sim_2v2_physics_realtime_factor")
    return value >= 25.0 and physics is not None and value >= 0.5 * physics


def _serve_met(value: float, figures: Mapping[str, float | None]) -> bool:
    return value >= 1.0 and figures.get("serve_11v11_late_frames") == 0


def _at_most(bound: float) -> Callable[[float, Mapping[str, float | None]], bool]:
    return lambda value, figures: value <= bound


def _at_least(bound: float) -> Callable[[float, Mapping[str, float | None]], bool]:
    return lambda value, figures: value >= bound


FIGURES: tuple[Figure, ...] = (
    Figure(
        "tick_11v11_median_us",
        "tick_11v11",
        _us,
        "<= 500",
        _at_most(500.0),
        _reference(_reference_us, unit="µs"),
    ),
    Figure(
        "arbitration_vs_pytrees_ratio",
        "arbitration_batch",
        _ratio,
        ">= 50",
        _at_least(50.0),
        _reference(_reference_us, unit="µs per frame"),
    ),
    Figure(
        "sim_2v2_realtime_factor",
        "match_2v2",
        _factor,
        ">= 25 and >= 0.5 x sim_2v2_physics_realtime_factor",
        _sim_2v2_met,
        _reference(_reference_factor, unit="real-time factor"),
    ),
    Figure(
        "sim_2v2_physics_realtime_factor",
        "match_2v2",
        _reference_factor,
        reference=_reference(_factor, "the whole match of the same world (real-time factor)"),
    ),
    Figure(
        "sim_11v11_realtime_factor",
        "match_11v11",
        _factor,
        ">= 10",
        _at_least(10.0),
        _reference(_reference_factor, unit="real-time factor"),
    ),
    Figure(
        "serve_11v11_realtime_margin",
        "serve_11v11",
        _extra("realtime_margin"),
        ">= 1.0, no late frames",
        _serve_met,
        _reference(_field_alone, "the field alone, no stack: FieldServer.step's real-time factor"),
        detail=("late_frames", "field_late", "radio_gaps", "held_realtime"),
    ),
    Figure(
        "recording_overhead_pct",
        "recording_loop_11v11",
        _recording_pct,
        "<= 5",
        _at_most(5.0),
        _reference(_reference_us, unit="µs"),
    ),
    Figure(
        "replay_realtime_factor",
        "replay_2v2",
        _extra("replay_realtime_factor"),
        ">= 100",
        _at_least(100.0),
        _reference(_extra("file_realtime_factor"), "reading the file alone (real-time factor)"),
    ),
    Figure("vision_decode_us", "vision_decode", _us, reference=_reference(_reference_us, unit="µs")),
    Figure("tracker_frame_us", "tracker_frame", _us, reference=_reference(_reference_us, unit="µs")),
    Figure("radio_encode_us", "radio_encode_commands", _us, reference=_reference(_reference_us, unit="µs")),
    Figure("radio_decode_us", "radio_decode", _us, reference=_reference(_reference_us, unit="µs")),
    Figure("order_decide_11_us", "order_decide_11", _us, reference=_reference(_reference_us, unit="µs")),
)
"""Issue 12's table, in its order. The keys are stable: scripts read them."""

KEYS: tuple[str, ...] = tuple(figure.key for figure in FIGURES)

# Figures a met test reads that are not summary keys of their own.
_SIDE_FIGURES: dict[str, tuple[str, Callable[[Result], float | None]]] = {
    "serve_11v11_late_frames": ("serve_11v11", _extra("late_frames")),
}


def summarize(results: Sequence[Result]) -> dict[str, dict[str, Any]]:
    """The summary of ``results`` (one run's rows); see the module docstring."""
    rows = {result.key: result for result in results if result.key is not None}
    values: dict[str, float | None] = {}
    for figure in FIGURES:
        row = rows.get(figure.row)
        values[figure.key] = None if row is None else _finite(figure.value(row))
    for name, (row_key, read) in _SIDE_FIGURES.items():
        row = rows.get(row_key)
        values[name] = None if row is None else read(row)
    summary: dict[str, dict[str, Any]] = {}
    for figure in FIGURES:
        row, value = rows.get(figure.row), values[figure.key]
        entry: dict[str, Any] = {
            "value": None if value is None else round(value, 3),
            "target": figure.target,
            "reference": None,
            "met": None,
        }
        if row is not None and figure.reference is not None:
            reference = figure.reference(row, values)
            if reference is not None and reference.get("value") is not None:
                reference["value"] = round(reference["value"], 3)
            entry["reference"] = reference
        if row is not None and figure.detail:
            entry["detail"] = {name: (row.extra or {}).get(name) for name in figure.detail}
        if value is not None and figure.met is not None:
            entry["met"] = figure.met(value, values)
        if row is None:
            entry["reason"] = f"row {figure.row!r} did not run"
        elif value is None:
            entry["reason"] = f"row {figure.row!r} has no such figure"
        summary[figure.key] = entry
    return summary


def _finite(value: float | None) -> float | None:
    return value if value is None or math.isfinite(value) else None


def table(summary: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The printed summary: key, value, target, met; then the note on what to trust."""
    rows = [("key", "value", "target", "met")]
    for key, entry in summary.items():
        value = entry["value"]
        met = {True: "yes", False: "NO", None: "-"}[entry["met"]]
        rows.append((key, "-" if value is None else f"{value:.4g}", entry["target"] or "(reported)", met))
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    lines = [f"{k:<{widths[0]}}  {v:>{widths[1]}}  {t:<{widths[2]}}  {m}" for k, v, t, m in rows]
    return ["", 'summary (build/bench.json "summary"):', *lines, TRUST_NOTE]
