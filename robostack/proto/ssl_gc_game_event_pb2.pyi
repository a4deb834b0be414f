from robostack.proto import ssl_gc_common_pb2 as _ssl_gc_common_pb2
from robostack.proto import ssl_gc_geometry_pb2 as _ssl_gc_geometry_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf.internal import enum_type_wrapper as _enum_type_wrapper
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class GameEvent(_message.Message):
    __slots__ = ("id", "type", "origin", "created_timestamp", "ball_left_field_touch_line", "ball_left_field_goal_line", "aimless_kick", "goal", "possible_goal", "invalid_goal", "bot_too_fast_in_stop", "defender_too_close_to_kick_point", "placement_succeeded", "placement_failed", "no_progress_in_game")
    class Type(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
        __slots__ = ()
        UNKNOWN_GAME_EVENT_TYPE: _ClassVar[GameEvent.Type]
        BALL_LEFT_FIELD_TOUCH_LINE: _ClassVar[GameEvent.Type]
        BALL_LEFT_FIELD_GOAL_LINE: _ClassVar[GameEvent.Type]
        AIMLESS_KICK: _ClassVar[GameEvent.Type]
        ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA: _ClassVar[GameEvent.Type]
        DEFENDER_IN_DEFENSE_AREA: _ClassVar[GameEvent.Type]
        BOUNDARY_CROSSING: _ClassVar[GameEvent.Type]
        KEEPER_HELD_BALL: _ClassVar[GameEvent.Type]
        BOT_DRIBBLED_BALL_TOO_FAR: _ClassVar[GameEvent.Type]
        BOT_PUSHED_BOT: _ClassVar[GameEvent.Type]
        BOT_HELD_BALL_DELIBERATELY: _ClassVar[GameEvent.Type]
        BOT_TIPPED_OVER: _ClassVar[GameEvent.Type]
        BOT_DROPPED_PARTS: _ClassVar[GameEvent.Type]
        ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA: _ClassVar[GameEvent.Type]
        BOT_KICKED_BALL_TOO_FAST: _ClassVar[GameEvent.Type]
        BOT_CRASH_UNIQUE: _ClassVar[GameEvent.Type]
        BOT_CRASH_DRAWN: _ClassVar[GameEvent.Type]
        DEFENDER_TOO_CLOSE_TO_KICK_POINT: _ClassVar[GameEvent.Type]
        BOT_TOO_FAST_IN_STOP: _ClassVar[GameEvent.Type]
        BOT_INTERFERED_PLACEMENT: _ClassVar[GameEvent.Type]
        EXCESSIVE_BOT_SUBSTITUTION: _ClassVar[GameEvent.Type]
        POSSIBLE_GOAL: _ClassVar[GameEvent.Type]
        GOAL: _ClassVar[GameEvent.Type]
        INVALID_GOAL: _ClassVar[GameEvent.Type]
        ATTACKER_DOUBLE_TOUCHED_BALL: _ClassVar[GameEvent.Type]
        PLACEMENT_SUCCEEDED: _ClassVar[GameEvent.Type]
        PENALTY_KICK_FAILED: _ClassVar[GameEvent.Type]
        NO_PROGRESS_IN_GAME: _ClassVar[GameEvent.Type]
        PLACEMENT_FAILED: _ClassVar[GameEvent.Type]
        MULTIPLE_CARDS: _ClassVar[GameEvent.Type]
        MULTIPLE_FOULS: _ClassVar[GameEvent.Type]
        BOT_SUBSTITUTION: _ClassVar[GameEvent.Type]
        TOO_MANY_ROBOTS: _ClassVar[GameEvent.Type]
        CHALLENGE_FLAG: _ClassVar[GameEvent.Type]
        CHALLENGE_FLAG_HANDLED: _ClassVar[GameEvent.Type]
        EMERGENCY_STOP: _ClassVar[GameEvent.Type]
        UNSPORTING_BEHAVIOR_MINOR: _ClassVar[GameEvent.Type]
        UNSPORTING_BEHAVIOR_MAJOR: _ClassVar[GameEvent.Type]
        PREPARED: _ClassVar[GameEvent.Type]
        INDIRECT_GOAL: _ClassVar[GameEvent.Type]
        CHIPPED_GOAL: _ClassVar[GameEvent.Type]
        KICK_TIMEOUT: _ClassVar[GameEvent.Type]
        ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA: _ClassVar[GameEvent.Type]
        ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA_SKIPPED: _ClassVar[GameEvent.Type]
        BOT_CRASH_UNIQUE_SKIPPED: _ClassVar[GameEvent.Type]
        BOT_PUSHED_BOT_SKIPPED: _ClassVar[GameEvent.Type]
        DEFENDER_IN_DEFENSE_AREA_PARTIALLY: _ClassVar[GameEvent.Type]
        MULTIPLE_PLACEMENT_FAILURES: _ClassVar[GameEvent.Type]
    UNKNOWN_GAME_EVENT_TYPE: GameEvent.Type
    BALL_LEFT_FIELD_TOUCH_LINE: GameEvent.Type
    BALL_LEFT_FIELD_GOAL_LINE: GameEvent.Type
    AIMLESS_KICK: GameEvent.Type
    ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA: GameEvent.Type
    DEFENDER_IN_DEFENSE_AREA: GameEvent.Type
    BOUNDARY_CROSSING: GameEvent.Type
    KEEPER_HELD_BALL: GameEvent.Type
    BOT_DRIBBLED_BALL_TOO_FAR: GameEvent.Type
    BOT_PUSHED_BOT: GameEvent.Type
    BOT_HELD_BALL_DELIBERATELY: GameEvent.Type
    BOT_TIPPED_OVER: GameEvent.Type
    BOT_DROPPED_PARTS: GameEvent.Type
    ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA: GameEvent.Type
    BOT_KICKED_BALL_TOO_FAST: GameEvent.Type
    BOT_CRASH_UNIQUE: GameEvent.Type
    BOT_CRASH_DRAWN: GameEvent.Type
    DEFENDER_TOO_CLOSE_TO_KICK_POINT: GameEvent.Type
    BOT_TOO_FAST_IN_STOP: GameEvent.Type
    BOT_INTERFERED_PLACEMENT: GameEvent.Type
    EXCESSIVE_BOT_SUBSTITUTION: GameEvent.Type
    POSSIBLE_GOAL: GameEvent.Type
    GOAL: GameEvent.Type
    INVALID_GOAL: GameEvent.Type
    ATTACKER_DOUBLE_TOUCHED_BALL: GameEvent.Type
    PLACEMENT_SUCCEEDED: GameEvent.Type
    PENALTY_KICK_FAILED: GameEvent.Type
    NO_PROGRESS_IN_GAME: GameEvent.Type
    PLACEMENT_FAILED: GameEvent.Type
    MULTIPLE_CARDS: GameEvent.Type
    MULTIPLE_FOULS: GameEvent.Type
    BOT_SUBSTITUTION: GameEvent.Type
    TOO_MANY_ROBOTS: GameEvent.Type
    CHALLENGE_FLAG: GameEvent.Type
    CHALLENGE_FLAG_HANDLED: GameEvent.Type
    EMERGENCY_STOP: GameEvent.Type
    UNSPORTING_BEHAVIOR_MINOR: GameEvent.Type
    UNSPORTING_BEHAVIOR_MAJOR: GameEvent.Type
    PREPARED: GameEvent.Type
    INDIRECT_GOAL: GameEvent.Type
    CHIPPED_GOAL: GameEvent.Type
    KICK_TIMEOUT: GameEvent.Type
    ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA: GameEvent.Type
    ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA_SKIPPED: GameEvent.Type
    BOT_CRASH_UNIQUE_SKIPPED: GameEvent.Type
    BOT_PUSHED_BOT_SKIPPED: GameEvent.Type
    DEFENDER_IN_DEFENSE_AREA_PARTIALLY: GameEvent.Type
    MULTIPLE_PLACEMENT_FAILURES: GameEvent.Type
    class BallLeftField(_message.Message):
        __slots__ = ("by_team", "by_bot", "location")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        BY_BOT_FIELD_NUMBER: _ClassVar[int]
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        by_bot: int
        location: _ssl_gc_geometry_pb2.Vector2
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., by_bot: _Optional[int] = ..., location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ...) -> None: ...
    class AimlessKick(_message.Message):
        __slots__ = ("by_team", "by_bot", "location", "kick_location")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        BY_BOT_FIELD_NUMBER: _ClassVar[int]
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        KICK_LOCATION_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        by_bot: int
        location: _ssl_gc_geometry_pb2.Vector2
        kick_location: _ssl_gc_geometry_pb2.Vector2
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., by_bot: _Optional[int] = ..., location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., kick_location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ...) -> None: ...
    class Goal(_message.Message):
        __slots__ = ("by_team", "kicking_team", "kicking_bot", "location", "kick_location", "max_ball_height", "num_robots_by_team", "last_touch_by_team", "message")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        KICKING_TEAM_FIELD_NUMBER: _ClassVar[int]
        KICKING_BOT_FIELD_NUMBER: _ClassVar[int]
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        KICK_LOCATION_FIELD_NUMBER: _ClassVar[int]
        MAX_BALL_HEIGHT_FIELD_NUMBER: _ClassVar[int]
        NUM_ROBOTS_BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        LAST_TOUCH_BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        MESSAGE_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        kicking_team: _ssl_gc_common_pb2.Team
        kicking_bot: int
        location: _ssl_gc_geometry_pb2.Vector2
        kick_location: _ssl_gc_geometry_pb2.Vector2
        max_ball_height: float
        num_robots_by_team: int
        last_touch_by_team: int
        message: str
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., kicking_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., kicking_bot: _Optional[int] = ..., location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., kick_location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., max_ball_height: _Optional[float] = ..., num_robots_by_team: _Optional[int] = ..., last_touch_by_team: _Optional[int] = ..., message: _Optional[str] = ...) -> None: ...
    class BotTooFastInStop(_message.Message):
        __slots__ = ("by_team", "by_bot", "location", "speed")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        BY_BOT_FIELD_NUMBER: _ClassVar[int]
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        SPEED_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        by_bot: int
        location: _ssl_gc_geometry_pb2.Vector2
        speed: float
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., by_bot: _Optional[int] = ..., location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., speed: _Optional[float] = ...) -> None: ...
    class DefenderTooCloseToKickPoint(_message.Message):
        __slots__ = ("by_team", "by_bot", "location", "distance")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        BY_BOT_FIELD_NUMBER: _ClassVar[int]
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        DISTANCE_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        by_bot: int
        location: _ssl_gc_geometry_pb2.Vector2
        distance: float
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., by_bot: _Optional[int] = ..., location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., distance: _Optional[float] = ...) -> None: ...
    class PlacementSucceeded(_message.Message):
        __slots__ = ("by_team", "time_taken", "precision", "distance")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        TIME_TAKEN_FIELD_NUMBER: _ClassVar[int]
        PRECISION_FIELD_NUMBER: _ClassVar[int]
        DISTANCE_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        time_taken: float
        precision: float
        distance: float
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., time_taken: _Optional[float] = ..., precision: _Optional[float] = ..., distance: _Optional[float] = ...) -> None: ...
    class PlacementFailed(_message.Message):
        __slots__ = ("by_team", "remaining_distance", "nearest_own_bot_distance")
        BY_TEAM_FIELD_NUMBER: _ClassVar[int]
        REMAINING_DISTANCE_FIELD_NUMBER: _ClassVar[int]
        NEAREST_OWN_BOT_DISTANCE_FIELD_NUMBER: _ClassVar[int]
        by_team: _ssl_gc_common_pb2.Team
        remaining_distance: float
        nearest_own_bot_distance: float
        def __init__(self, by_team: _Optional[_Union[_ssl_gc_common_pb2.Team, str]] = ..., remaining_distance: _Optional[float] = ..., nearest_own_bot_distance: _Optional[float] = ...) -> None: ...
    class NoProgressInGame(_message.Message):
        __slots__ = ("location", "time")
        LOCATION_FIELD_NUMBER: _ClassVar[int]
        TIME_FIELD_NUMBER: _ClassVar[int]
        location: _ssl_gc_geometry_pb2.Vector2
        time: float
        def __init__(self, location: _Optional[_Union[_ssl_gc_geometry_pb2.Vector2, _Mapping]] = ..., time: _Optional[float] = ...) -> None: ...
    ID_FIELD_NUMBER: _ClassVar[int]
    TYPE_FIELD_NUMBER: _ClassVar[int]
    ORIGIN_FIELD_NUMBER: _ClassVar[int]
    CREATED_TIMESTAMP_FIELD_NUMBER: _ClassVar[int]
    BALL_LEFT_FIELD_TOUCH_LINE_FIELD_NUMBER: _ClassVar[int]
    BALL_LEFT_FIELD_GOAL_LINE_FIELD_NUMBER: _ClassVar[int]
    AIMLESS_KICK_FIELD_NUMBER: _ClassVar[int]
    GOAL_FIELD_NUMBER: _ClassVar[int]
    POSSIBLE_GOAL_FIELD_NUMBER: _ClassVar[int]
    INVALID_GOAL_FIELD_NUMBER: _ClassVar[int]
    BOT_TOO_FAST_IN_STOP_FIELD_NUMBER: _ClassVar[int]
    DEFENDER_TOO_CLOSE_TO_KICK_POINT_FIELD_NUMBER: _ClassVar[int]
    PLACEMENT_SUCCEEDED_FIELD_NUMBER: _ClassVar[int]
    PLACEMENT_FAILED_FIELD_NUMBER: _ClassVar[int]
    NO_PROGRESS_IN_GAME_FIELD_NUMBER: _ClassVar[int]
    id: str
    type: GameEvent.Type
    origin: _containers.RepeatedScalarFieldContainer[str]
    created_timestamp: int
    ball_left_field_touch_line: GameEvent.BallLeftField
    ball_left_field_goal_line: GameEvent.BallLeftField
    aimless_kick: GameEvent.AimlessKick
    goal: GameEvent.Goal
    possible_goal: GameEvent.Goal
    invalid_goal: GameEvent.Goal
    bot_too_fast_in_stop: GameEvent.BotTooFastInStop
    defender_too_close_to_kick_point: GameEvent.DefenderTooCloseToKickPoint
    placement_succeeded: GameEvent.PlacementSucceeded
    placement_failed: GameEvent.PlacementFailed
    no_progress_in_game: GameEvent.NoProgressInGame
    def __init__(self, id: _Optional[str] = ..., type: _Optional[_Union[GameEvent.Type, str]] = ..., origin: _Optional[_Iterable[str]] = ..., created_timestamp: _Optional[int] = ..., ball_left_field_touch_line: _Optional[_Union[GameEvent.BallLeftField, _Mapping]] = ..., ball_left_field_goal_line: _Optional[_Union[GameEvent.BallLeftField, _Mapping]] = ..., aimless_kick: _Optional[_Union[GameEvent.AimlessKick, _Mapping]] = ..., goal: _Optional[_Union[GameEvent.Goal, _Mapping]] = ..., possible_goal: _Optional[_Union[GameEvent.Goal, _Mapping]] = ..., invalid_goal: _Optional[_Union[GameEvent.Goal, _Mapping]] = ..., bot_too_fast_in_stop: _Optional[_Union[GameEvent.BotTooFastInStop, _Mapping]] = ..., defender_too_close_to_kick_point: _Optional[_Union[GameEvent.DefenderTooCloseToKickPoint, _Mapping]] = ..., placement_succeeded: _Optional[_Union[GameEvent.PlacementSucceeded, _Mapping]] = ..., placement_failed: _Optional[_Union[GameEvent.PlacementFailed, _Mapping]] = ..., no_progress_in_game: _Optional[_Union[GameEvent.NoProgressInGame, _Mapping]] = ...) -> None: ...
