from robostack.proto import ssl_vision_geometry_pb2 as _ssl_vision_geometry_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class SSL_GeometryFieldSize(_message.Message):
    __slots__ = ("line_width", "field_length", "field_width", "boundary_width", "referee_width", "goal_width", "goal_depth", "goal_wall_width", "center_circle_radius", "defense_radius", "defense_stretch", "free_kick_from_defense_dist", "penalty_spot_from_field_line_dist", "penalty_line_from_spot_dist")
    LINE_WIDTH_FIELD_NUMBER: _ClassVar[int]
    FIELD_LENGTH_FIELD_NUMBER: _ClassVar[int]
    FIELD_WIDTH_FIELD_NUMBER: _ClassVar[int]
    BOUNDARY_WIDTH_FIELD_NUMBER: _ClassVar[int]
    REFEREE_WIDTH_FIELD_NUMBER: _ClassVar[int]
    GOAL_WIDTH_FIELD_NUMBER: _ClassVar[int]
    GOAL_DEPTH_FIELD_NUMBER: _ClassVar[int]
    GOAL_WALL_WIDTH_FIELD_NUMBER: _ClassVar[int]
    CENTER_CIRCLE_RADIUS_FIELD_NUMBER: _ClassVar[int]
    DEFENSE_RADIUS_FIELD_NUMBER: _ClassVar[int]
    DEFENSE_STRETCH_FIELD_NUMBER: _ClassVar[int]
    FREE_KICK_FROM_DEFENSE_DIST_FIELD_NUMBER: _ClassVar[int]
    PENALTY_SPOT_FROM_FIELD_LINE_DIST_FIELD_NUMBER: _ClassVar[int]
    PENALTY_LINE_FROM_SPOT_DIST_FIELD_NUMBER: _ClassVar[int]
    line_width: int
    field_length: int
    field_width: int
    boundary_width: int
    referee_width: int
    goal_width: int
    goal_depth: int
    goal_wall_width: int
    center_circle_radius: int
    defense_radius: int
    defense_stretch: int
    free_kick_from_defense_dist: int
    penalty_spot_from_field_line_dist: int
    penalty_line_from_spot_dist: int
    def __init__(self, line_width: _Optional[int] = ..., field_length: _Optional[int] = ..., field_width: _Optional[int] = ..., boundary_width: _Optional[int] = ..., referee_width: _Optional[int] = ..., goal_width: _Optional[int] = ..., goal_depth: _Optional[int] = ..., goal_wall_width: _Optional[int] = ..., center_circle_radius: _Optional[int] = ..., defense_radius: _Optional[int] = ..., defense_stretch: _Optional[int] = ..., free_kick_from_defense_dist: _Optional[int] = ..., penalty_spot_from_field_line_dist: _Optional[int] = ..., penalty_line_from_spot_dist: _Optional[int] = ...) -> None: ...

class SSL_GeometryData(_message.Message):
    __slots__ = ("field", "calib")
    FIELD_FIELD_NUMBER: _ClassVar[int]
    CALIB_FIELD_NUMBER: _ClassVar[int]
    field: SSL_GeometryFieldSize
    calib: _containers.RepeatedCompositeFieldContainer[_ssl_vision_geometry_pb2.SSL_GeometryCameraCalibration]
    def __init__(self, field: _Optional[_Union[SSL_GeometryFieldSize, _Mapping]] = ..., calib: _Optional[_Iterable[_Union[_ssl_vision_geometry_pb2.SSL_GeometryCameraCalibration, _Mapping]]] = ...) -> None: ...
