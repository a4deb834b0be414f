"""``build/bench.json``'s summary keeps issue 12's keys and targets: assembled from tiny made-up rows, not timed."""

from __future__ import annotations

import dataclasses

from tools.benchmarks.harness import Result
from tools.benchmarks.summary import FIGURES, KEYS, TRUST_NOTE, summarize, table

# Issue 12's table, written out here so that renaming a key or moving a target fails this test.
TARGETS = {
    "tick_11v11_median_us": "<= 500",
    "arbitration_vs_pytrees_ratio": ">= 50",
    "sim_2v2_realtime_factor": ">= 25 and >= 0.5 x sim_2v2_physics_realtime_factor",
    "sim_2v2_physics_realtime_factor": None,
    "sim_11v11_realtime_factor": ">= 10",
    "serve_11v11_realtime_margin": ">= 1.0, no late frames",
    "recording_overhead_pct": "<= 5",
    "replay_realtime_factor": ">= 100",
    "vision_decode_us": None,
    "tracker_frame_us": None,
    "radio_encode_us": None,
    "radio_decode_us": None,
    "order_decide_11_us": None,
}


def row(key: str, median_s: float, reference_s: float | None = None, **extra: float) -> Result:
    return Result(
        name=key,
        subject="subject",
        median_s=median_s,
        reference="reference",
        reference_median_s=reference_s,
        ratio=None if reference_s is None else reference_s / median_s,
        unit="call",
        samples=3,
        extra=extra or None,
        key=key,
    )


def rows() -> list[Result]:
    """One made-up row per row key the summary reads: a run that meets every target."""
    return [
        row("tick_11v11", 400e-6, 300e-6),
        row("arbitration_batch", 2e-6, 200e-6),
        row("match_2v2", 1 / 30, 1 / 50),
        row("match_11v11", 1 / 12, 1 / 40),
        row("serve_11v11", 2e-3, realtime_margin=3.0, late_frames=0),
        row("recording_loop_11v11", 10e-6, 500e-6),
        row("replay_2v2", 0.02, 0.001, replay_realtime_factor=150.0, file_realtime_factor=900.0),
        row("vision_decode", 50e-6, 2e-6),
        row("tracker_frame", 100e-6, 2e-6),
        row("radio_encode_commands", 20e-6, 5e-6),
        row("radio_decode", 30e-6, 15e-6),
        row("order_decide_11", 300e-6, 4e-3),
    ]


def test_every_key_of_the_issue_is_there_with_its_target() -> None:
    summary = summarize(rows())
    assert list(summary) == list(TARGETS) == list(KEYS)
    for key, entry in summary.items():
        assert set(entry) >= {"value", "target", "reference", "met"}, key
        assert entry["target"] == TARGETS[key], key
        assert entry["value"] is not None, key
        assert entry["met"] is (None if TARGETS[key] is None else True), key
        assert "reason" not in entry, key


def test_the_values_are_read_from_the_rows() -> None:
    summary = summarize(rows())
    assert summary["tick_11v11_median_us"]["value"] == 400.0
    assert summary["tick_11v11_median_us"]["reference"]["value"] == 300.0
    assert (
        summary["tick_11v11_median_us"]["reference"]["ratio"] == 0.75
    )  # the parts' share, timed alternately
    assert summary["arbitration_vs_pytrees_ratio"]["value"] == 100.0
    assert summary["sim_2v2_realtime_factor"]["value"] == 30.0
    assert summary["sim_2v2_physics_realtime_factor"]["value"] == 50.0
    assert summary["recording_overhead_pct"]["value"] == 2.0
    assert summary["replay_realtime_factor"]["reference"]["value"] == 900.0
    assert summary["serve_11v11_realtime_margin"]["detail"]["late_frames"] == 0
    # the frame encode the stack sends with, not frames.encode(RadioFrame) (row radio_encode), and its reference
    assert summary["radio_encode_us"]["value"] == 20.0
    assert summary["radio_encode_us"]["reference"]["value"] == 5.0
    assert summary["radio_encode_us"]["reference"]["ratio"] == 0.25


def test_met_follows_each_target() -> None:
    missed = [
        dataclasses.replace(result, median_s=600e-6) if result.key == "tick_11v11" else result
        for result in rows()
    ]
    missed = [
        row("match_2v2", 1 / 30, 1 / 70) if r.key == "match_2v2" else r for r in missed
    ]  # < 0.5 x physics
    missed = [
        row("serve_11v11", 2e-3, realtime_margin=3.0, late_frames=1) if r.key == "serve_11v11" else r
        for r in missed
    ]
    summary = summarize(missed)
    assert summary["tick_11v11_median_us"]["met"] is False
    assert summary["sim_2v2_realtime_factor"]["met"] is False
    assert summary["serve_11v11_realtime_margin"]["met"] is False
    assert summary["arbitration_vs_pytrees_ratio"]["met"] is True


def test_a_row_that_did_not_run_leaves_its_keys_empty_and_says_why() -> None:
    summary = summarize([r for r in rows() if r.key not in ("match_2v2", "serve_11v11")])
    assert list(summary) == list(TARGETS)
    for key in ("sim_2v2_realtime_factor", "sim_2v2_physics_realtime_factor", "serve_11v11_realtime_margin"):
        assert summary[key]["value"] is None and summary[key]["met"] is None
        assert summary[key]["target"] == TARGETS[key]
        assert "did not run" in summary[key]["reason"]
    no_margin = [row("serve_11v11", 2e-3, late_frames=0) if r.key == "serve_11v11" else r for r in rows()]
    assert "no such figure" in summarize(no_margin)["serve_11v11_realtime_margin"]["reason"]


def test_the_table_ends_with_what_to_trust() -> None:
    lines = table(summarize(rows()))
    assert lines[-1] == TRUST_NOTE and "Ratios are the figures to trust" in TRUST_NOTE
    assert all(any(line.startswith(figure.key) for line in lines) for figure in FIGURES)
