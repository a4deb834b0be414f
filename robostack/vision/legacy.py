"""The 2010/2014 legacy SSL-Vision datagram (port 10005, log type 2), read into the same ``VisionPacket``.

Its detection frame is the modern one; only the geometry differs (other field numbers, and a defense area made
of two quarter circles and a stretch). Old competition logs are full of these, so log replay must read them.
The defense area is mapped to the rectangle that bounds it (depth = radius, width = 2·radius + stretch): the
rules' rectangle replaced the quarter circles in 2018, and the bounding rectangle is the conservative reading.
"""

from __future__ import annotations

from robostack.model.world import FieldGeometry
from robostack.proto import parse
from robostack.proto import ssl_vision_geometry_legacy_pb2 as legacy_geometry_pb2
from robostack.proto import ssl_vision_wrapper_legacy_pb2 as legacy_wrapper_pb2
from robostack.proto.units import ABSURD_M, MM
from robostack.vision.codec import VisionPacket, detection_from_proto
from robostack.vision.errors import VisionDecodeError

ABSURD_MM = ABSURD_M * MM  # the legacy field sizes are integer millimetres


def decode_vision_legacy(datagram: bytes) -> VisionPacket:
    """Decode one ``RoboCup2014Legacy.Wrapper.SSL_WrapperPacket``; raise ``VisionDecodeError`` if unusable."""
    packet = parse(legacy_wrapper_pb2.SSL_WrapperPacket(), datagram, VisionDecodeError)
    has_detection, has_geometry = packet.HasField("detection"), packet.HasField("geometry")
    if not (has_detection or has_geometry):
        raise VisionDecodeError("empty", "wrapper without detection or geometry")
    dropped: list[tuple[str, str]] = []
    return VisionPacket(
        detection=detection_from_proto(packet.detection, dropped) if has_detection else None,
        geometry=legacy_geometry(packet.geometry.field) if has_geometry else None,
        dropped=tuple(dropped),
    )


def legacy_geometry(size: legacy_geometry_pb2.SSL_GeometryFieldSize) -> FieldGeometry:
    """The legacy field parameters as a ``FieldGeometry`` (defense area: its bounding rectangle)."""
    values = {field.name: value for field, value in size.ListFields()}
    for name, value in values.items():
        if not 0 <= value <= ABSURD_MM:
            raise VisionDecodeError("absurd_value", f"geometry.{name} = {value} mm")
    if size.field_length == 0 or size.field_width == 0 or size.goal_width == 0:
        raise VisionDecodeError("absurd_value", "geometry: zero field length, width or goal width")
    return FieldGeometry(
        length=size.field_length / MM,
        width=size.field_width / MM,
        goal_width=size.goal_width / MM,
        goal_depth=size.goal_depth / MM,
        boundary_width=size.boundary_width / MM,
        boundary_width_goal_line=size.boundary_width / MM,
        penalty_area_depth=size.defense_radius / MM,
        penalty_area_width=(2 * size.defense_radius + size.defense_stretch) / MM,
        center_circle_radius=size.center_circle_radius / MM,
        line_thickness=size.line_width / MM,
        goal_center_to_penalty_mark=(size.field_length / 2 - size.penalty_spot_from_field_line_dist) / MM,
    )
