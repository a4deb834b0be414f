"""Fuzz the file inputs: SSL log files and the TOML files (team, ordering, plans, p̂).

A damaged SSL log never raises past the file header, and every byte after it is accounted for: read as a
record, skipped as corrupt (``skipped_bytes``), or lost to a cut at the end (``truncated_at``). A damaged or
absurd TOML file is a ``ConfigError`` naming the file, nothing else.
"""

from __future__ import annotations

import gzip
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from robostack.core.planfile import load_ordering, load_p_hat, load_plans
from robostack.errors import ConfigError
from robostack.ssllog import LogReader, LogWriter, MessageType
from robostack.ssllog.format import FILE_HEADER, RECORD_HEADER
from robostack.team_config import load_team
from tests.budgets import budgets
from tests.fuzz.mutations import hostile
from tests.fuzz.samples import EVERY, REFEREE, VISION

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _log(path: Path, rng: np.random.Generator, records: int) -> None:
    with LogWriter(path) as writer:
        for index in range(records):
            kind = MessageType.SSL_REFBOX_2013 if index % 10 == 0 else MessageType.SSL_VISION_2014
            payload = (REFEREE if kind is MessageType.SSL_REFBOX_2013 else VISION)[index % 2]
            writer.write(1_700_000_000_000_000_000 + index * 16_000_000, kind, payload + rng.bytes(index % 7))


@budgets(quick=30, long=1500)
@pytest.mark.parametrize("suffix", [".log", ".log.gz"])
def test_a_damaged_log_accounts_for_every_byte(tmp_path: Path, budget: int, suffix: str) -> None:
    rng = np.random.default_rng(11)
    clean = tmp_path / "clean.log"
    _log(clean, rng, 60)
    data = clean.read_bytes()
    body = data[FILE_HEADER.size :]
    for trial in range(budget):
        damaged = hostile([body], [bytes(body[::-1])], 1, seed=trial)[0]
        path = tmp_path / f"damaged{suffix}"
        raw = data[: FILE_HEADER.size] + damaged
        path.write_bytes(gzip.compress(raw) if suffix.endswith("gz") else raw)
        with LogReader(path) as reader:
            used = sum(RECORD_HEADER.size + len(record.payload) for record in reader)
        lost = (len(raw) - reader.truncated_at) if reader.truncated_at is not None else 0
        assert used + reader.skipped_bytes + lost == len(damaged), (trial, reader.gaps, reader.truncated_at)


def _every_toml_loader() -> dict[str, tuple[Callable[[Path], Any], str]]:
    return {
        "team": (load_team, (EXAMPLES / "team.toml").read_text()),
        "ordering": (load_ordering, (EXAMPLES / "order.toml").read_text()),
        "plans": (load_plans, (EXAMPLES / "plans" / "soccer.toml").read_text()),
        "p_hat": (load_p_hat, (EXAMPLES / "plans" / "soccer_p_hat.toml").read_text()),
    }


ABSURD_VALUES = [
    "nan",
    "inf",
    "-inf",
    "1e999",
    "9" * 5000,
    "-1",
    '"\\u0000"',
    "[[[[[[[[]]]]]]]]",
    "{a={b={c=1}}}",
]


@budgets(quick=60, long=3000)
@pytest.mark.parametrize("kind", sorted(_every_toml_loader()))
def test_a_damaged_or_absurd_toml_file_is_a_config_error_naming_it(
    tmp_path: Path, kind: str, budget: int
) -> None:
    load, text = _every_toml_loader()[kind]
    if kind == "team":  # its ordering key names a file beside it
        (tmp_path / "order.toml").write_text((EXAMPLES / "order.toml").read_text())
    rng = np.random.default_rng(len(kind))
    lines = text.splitlines()
    variants = hostile([text.encode()], [sample[:200] for sample in EVERY], budget // 2, seed=len(text))
    for _ in range(budget - len(variants)):  # one value replaced by an absurd one
        index = int(rng.integers(len(lines)))
        key, sep, _ = lines[index].partition("=")
        absurd = ABSURD_VALUES[int(rng.integers(len(ABSURD_VALUES)))]
        variants.append(
            "\n".join([*lines[:index], f"{key}= {absurd}" if sep else absurd, *lines[index + 1 :]]).encode()
        )
    path = tmp_path / f"{kind}.toml"
    for variant in variants:
        path.write_bytes(variant)
        try:
            loaded = load(path)
        except ConfigError as error:
            assert str(path) in str(error) and "\n" not in str(error)
            continue
        for value in getattr(loaded, "values", lambda: ())():
            assert not isinstance(value, float) or math.isfinite(value)
