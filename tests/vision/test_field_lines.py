"""The defense areas' side lines in grSim's and ssl-vision's conventions: what the encoder draws for each, and the
decoder reading the defense area from the lines of either when a simulator leaves its parameters out."""

from __future__ import annotations

import dataclasses

import pytest

from robostack.model.world import FieldGeometry
from robostack.proto import ssl_vision_wrapper_pb2
from robostack.vision.codec import FieldLines, VisionDecodeError, decode_vision, encode_geometry

# (p1.x, p1.y, p2.x, p2.y) in mm on the Division A field (12 × 9 m, defense area 3.6 × 1.8 m), from grSim's
# src/sslworld.cpp (addFieldLinesArcs) and ssl-vision's src/shared/util/field.cpp (updateFieldLinesAndArcs)
SIDES: dict[FieldLines, dict[str, tuple[float, ...]]] = {
    FieldLines.GRSIM: {
        "LeftFieldLeftPenaltyStretch": (-6000, 1800, -4200, 1800),
        "LeftFieldRightPenaltyStretch": (-6000, -1800, -4200, -1800),
        "RightFieldLeftPenaltyStretch": (6000, -1800, 4200, -1800),
        "RightFieldRightPenaltyStretch": (6000, 1800, 4200, 1800),
    },
    FieldLines.SSL_VISION: {
        "LeftFieldLeftPenaltyStretch": (-6000, -1800, -4200, -1800),
        "LeftFieldRightPenaltyStretch": (-6000, 1800, -4200, 1800),
        "RightFieldLeftPenaltyStretch": (6000, 1800, 4200, 1800),
        "RightFieldRightPenaltyStretch": (6000, -1800, 4200, -1800),
    },
}


def _packet(lines: FieldLines) -> ssl_vision_wrapper_pb2.SSL_WrapperPacket:
    return ssl_vision_wrapper_pb2.SSL_WrapperPacket.FromString(
        encode_geometry(FieldGeometry.division_a(), field_lines=lines)
    )


@pytest.mark.parametrize("lines", list(FieldLines))
def test_each_convention_names_the_side_lines_as_its_program_does_and_the_front_lines_alike(lines):
    size = _packet(lines).geometry.field
    drawn = {line.name: (line.p1.x, line.p1.y, line.p2.x, line.p2.y) for line in size.field_lines}
    assert {name: drawn[name] for name in SIDES[lines]} == SIDES[lines]
    assert drawn["LeftPenaltyStretch"] == (-4200.0, -1800.0, -4200.0, 1800.0)
    assert drawn["RightPenaltyStretch"] == (4200.0, -1800.0, 4200.0, 1800.0)


@pytest.mark.parametrize("lines", list(FieldLines))
@pytest.mark.parametrize("keep", ["sides", "fronts"])
def test_the_decoder_reads_the_defense_area_from_the_lines_of_either_convention(lines, keep):
    unusual = dataclasses.replace(FieldGeometry.division_a(), penalty_area_depth=1.5, penalty_area_width=3.0)
    packet = ssl_vision_wrapper_pb2.SSL_WrapperPacket.FromString(encode_geometry(unusual, field_lines=lines))
    size = packet.geometry.field
    size.ClearField("penalty_area_depth")  # as grSim sends it: the defense area only in its lines
    size.ClearField("penalty_area_width")
    front = ("LeftPenaltyStretch", "RightPenaltyStretch")
    kept = [line for line in size.field_lines if (line.name in front) == (keep == "fronts")]
    del size.field_lines[:]
    size.field_lines.extend(kept)
    geometry = decode_vision(packet.SerializeToString()).geometry
    assert geometry is not None
    assert (geometry.penalty_area_depth, geometry.penalty_area_width) == pytest.approx((1.5, 3.0))


def test_without_parameters_or_lines_the_divisions_defense_area_is_used():
    packet = _packet(FieldLines.GRSIM)
    size = packet.geometry.field
    size.ClearField("penalty_area_depth")
    size.ClearField("penalty_area_width")
    del size.field_lines[:]
    geometry = decode_vision(packet.SerializeToString()).geometry
    assert (
        geometry is not None and geometry.penalty_area_depth == FieldGeometry.division_a().penalty_area_depth
    )


def test_an_absurd_line_is_refused_when_the_area_is_read_from_it():
    packet = _packet(FieldLines.SSL_VISION)
    size = packet.geometry.field
    size.ClearField("penalty_area_width")
    next(line for line in size.field_lines if line.name == "LeftFieldLeftPenaltyStretch").p1.y = 1e12
    with pytest.raises(VisionDecodeError):
        decode_vision(packet.SerializeToString())
