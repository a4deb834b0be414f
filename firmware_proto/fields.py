"""The bit layout of the two records, declared once: every scale, range and bit position lives here.

A record is an unsigned little-endian integer of ``size`` bytes; each field occupies ``width`` bits from bit
``offset`` (bit 0 is the least significant bit of byte 0). A scaled field carries ``round(value * per_unit)``,
rounded half away from zero (C's ``lround``), as two's complement when ``signed``. Decoding gives
``code / per_unit``, one correctly rounded IEEE-754 division, so the C and Python codecs agree bit for bit.

SPEC.md's tables are rendered from these tuples (``markdown_table``) and a test keeps them identical.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

from firmware_proto.errors import ErrorKind, FrameError


def round_half_away(value: float) -> int:
    """Round to the nearest integer, halves away from zero, exactly (C99 ``lround``)."""
    whole = math.trunc(value)
    if abs(value - whole) >= 0.5:  # the fractional part of a double is exact
        whole += 1 if value > 0 else -1
    return whole


@dataclass(frozen=True)
class Field:
    """One field of a record: where its bits are, how a value becomes a code, and what is legal."""

    name: str
    offset: int
    width: int
    minimum: float
    maximum: float
    per_unit: int = 1
    signed: bool = False
    unit: str = ""

    @cached_property
    def code_min(self) -> int:
        return round_half_away(self.minimum * self.per_unit)

    @cached_property
    def code_max(self) -> int:
        return round_half_away(self.maximum * self.per_unit)

    def quantise(self, value: float, path: str) -> int:
        """The code for ``value``; a ``FrameError`` naming ``path.name`` for NaN, ±inf or out of range."""
        if not self.minimum <= value <= self.maximum:  # NaN fails every comparison
            if not math.isfinite(value):
                raise FrameError(ErrorKind.VALUE, f"expected a finite number, got {value!r}", self.path(path))
            expected = f"expected {_num(self.minimum)}..{_num(self.maximum)}, got {value!r}"
            raise FrameError(ErrorKind.VALUE, expected, self.path(path))
        return round_half_away(value * self.per_unit)

    def path(self, record: str) -> str:
        """The name errors give this field inside the record at ``record`` (built only on errors)."""
        return f"{record}.{self.name}"


@dataclass(frozen=True)
class Layout:
    """A record's fields; bits no field covers are reserved: sent as 0, and a receiver rejects a 1."""

    name: str
    size: int
    fields: tuple[Field, ...]
    # (offset, mask, sign bit or 0, code_min, code_max) per field, precomputed: unpack is on the hot path
    _specs: tuple[tuple[int, int, int, int, int], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        specs = tuple(
            (f.offset, (1 << f.width) - 1, 1 << (f.width - 1) if f.signed else 0, f.code_min, f.code_max)
            for f in self.fields
        )
        object.__setattr__(self, "_specs", specs)

    @cached_property
    def reserved_mask(self) -> int:
        used = 0
        for f in self.fields:
            used |= ((1 << f.width) - 1) << f.offset
        return ((1 << (8 * self.size)) - 1) & ~used

    def by_name(self) -> Mapping[str, Field]:
        return {f.name: f for f in self.fields}

    def pack(self, codes: Sequence[int]) -> bytes:
        """Codes already checked by the record (``Field.quantise``) into the record's bytes."""
        word = 0
        for spec, code in zip(self._specs, codes, strict=True):
            word |= (code & spec[1]) << spec[0]
        return word.to_bytes(self.size, "little")

    def unpack(self, data: bytes, path: str) -> list[int]:
        """The codes of ``data``; ``FrameError(RANGE)`` naming the field for a code outside its range."""
        if len(data) != self.size:
            raise FrameError(ErrorKind.TRUNCATED, f"expected {self.size} bytes, got {len(data)}", path)
        word = int.from_bytes(data, "little")
        if word & self.reserved_mask:
            raise FrameError(ErrorKind.RANGE, "reserved bit set", path)
        codes = []
        for index, (offset, mask, sign, low, high) in enumerate(self._specs):
            code = (word >> offset) & mask
            if code & sign:
                code -= sign << 1
            if not low <= code <= high:
                where = self.fields[index].path(path)
                raise FrameError(ErrorKind.RANGE, f"code {code} outside {low}..{high}", where)
            codes.append(code)
        return codes


# Robot command: one robot, 8 bytes, so that it fits one classic CAN frame.
COMMAND = Layout(
    "RobotCommand",
    8,
    (
        Field("robot_id", 0, 4, 0, 15),
        Field("kick", 4, 2, 0, 2, unit="0 none, 1 flat, 2 chip"),
        Field("stop", 6, 1, 0, 1, unit="bool"),
        Field("estop", 7, 1, 0, 1, unit="bool"),
        Field("vx", 8, 14, -5.0, 5.0, per_unit=1000, signed=True, unit="m/s"),
        Field("vy", 22, 14, -5.0, 5.0, per_unit=1000, signed=True, unit="m/s"),
        Field("omega", 36, 14, -30.0, 30.0, per_unit=250, signed=True, unit="rad/s"),
        Field("kick_speed", 50, 8, 0.0, 6.5, per_unit=20, unit="m/s"),
        Field("dribbler", 58, 6, 0.0, 1.0, per_unit=50, unit="fraction of full speed"),
    ),
)

# Telemetry: one robot's report, 6 bytes (fits a CAN frame, same serial framing as commands).
TELEMETRY = Layout(
    "Telemetry",
    6,
    (
        Field("robot_id", 0, 4, 0, 15),
        Field("ball_in_dribbler", 4, 1, 0, 1, unit="bool"),
        Field("kicker_charged", 5, 1, 0, 1, unit="bool"),
        Field("seq_echo", 8, 16, 0, 65535),
        Field("battery", 24, 16, 0.0, 60.0, per_unit=1000, unit="V"),
        Field("faults", 40, 8, 0, 255, unit="bit set, see RobotFault"),
    ),
)

LAYOUTS = (COMMAND, TELEMETRY)


def _num(value: float) -> str:
    return f"{value:g}"


def markdown_table(layout: Layout) -> str:
    """The SPEC.md table of ``layout`` (kept equal to the spec by a test)."""
    rows = [
        "| field | bits | width | type | per unit | range (value) | range (code) | unit |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for f in layout.fields:
        bits = f"{f.offset}" if f.width == 1 else f"{f.offset}..{f.offset + f.width - 1}"
        kind = ("s" if f.signed else "u") + str(f.width)
        rows.append(
            f"| {f.name} | {bits} | {f.width} | {kind} | {f.per_unit} | {_num(f.minimum)}..{_num(f.maximum)} "
            f"| {f.code_min}..{f.code_max} | {f.unit} |"
        )
    return "\n".join(rows)
