"""Every benchmark module still runs: ``make bench QUICK=1`` in a subprocess, no module failed, every key measured.

The bench is not part of ``make test`` (speed is measured, not asserted), so a change that breaks a benchmark's
setup shows only when someone runs it — bench_tick failed unnoticed after the shared vision path was merged. This
runs the quick bench (≈ 1 minute) under ``-m slow`` and asserts nothing about its numbers, only that each module
ran and each summary key got a value.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tools.benchmarks.summary import KEYS

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_the_quick_bench_runs_every_module_and_fills_every_key(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    run = subprocess.run(
        [sys.executable, "-m", "tools.bench", "--quick", "--out", str(out)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert out.exists(), run.stderr[-2000:]
    report = json.loads(out.read_text())
    assert report["failed"] == {}, report["failed"]
    assert run.returncode == 0, run.stderr[-2000:]
    missing = [key for key in KEYS if report["summary"][key]["value"] is None]
    assert not missing, {key: report["summary"][key].get("reason") for key in missing}
