"""The model ↔ wire conversion: one kick table serves the stack (sending) and the sim's firmware (reading)."""

from __future__ import annotations

import math

import pytest

from firmware_proto import Kick
from robostack.model import Command, KickKind
from robostack.radio.wire import WireConverter, kick_from_wire, kick_to_wire


@pytest.mark.parametrize("kind", list(KickKind))
def test_every_kick_maps_to_the_wire_and_back(kind: KickKind) -> None:
    assert kick_from_wire(kick_to_wire(kind)) is kind


def test_the_kick_table_covers_every_wire_code() -> None:
    assert {kick_to_wire(kind) for kind in KickKind} == set(Kick)


def test_out_of_range_values_are_clamped_and_a_nan_becomes_a_stop() -> None:
    convert = WireConverter()
    record = convert(Command(1, vx=99.0, kick=KickKind.CHIP, kick_speed=3.0))
    assert record.kick is Kick.CHIP and record.vx < 99.0 and convert.clamped["vx"] == 1
    assert convert(Command(2, vy=math.nan)).stop and convert.stopped == 1
