"""The configuration mechanism: types from annotations, limits from metadata, mistakes named by dotted key."""

from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robostack.config import check, limits_of, load, setting, to_table, to_toml
from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import TeamColor
from robostack.pipeline import PipelineConfig
from robostack.referee.state_machine import GameStateConfig
from robostack.safety import SafetyConfig
from robostack.soccer.baseline import BaselineConfig
from robostack.soccer.motion import MotionLimits
from robostack.vision.filters import NoiseModel
from robostack.vision.tracker_config import TrackerConfig
from sim.camera_profiles import PROFILES, CameraProfile
from sim.config import WorldConfig
from sim.faults import LinkFaults
from sim.firmware import FirmwareConfig
from sim.match import MatchConfig
from sim.simproto import ControlLimits
from sim.wheels import WheelGeometry


class Mode(Enum):
    FAST = "fast"
    CAREFUL = "careful"


@dataclass(frozen=True, slots=True)
class Inner:
    sigma: float = setting(0.5, above=0.0)
    low: float = setting(0.0, minimum=0.0, maximum=1.0)
    high: float = setting(1.0, minimum=0.0, maximum=1.0)

    def __post_init__(self) -> None:
        check(self)
        if self.low > self.high:
            raise ConfigError("Inner", "low", f"at most high {self.high}", self.low)


@dataclass(frozen=True, slots=True)
class Outer:
    count: int = setting(3, minimum=1)
    rate: float = setting(0.5, minimum=0.0, below=1.0)
    enabled: bool = True
    label: str = "x"
    mode: Mode = Mode.FAST
    color: TeamColor | None = setting(None, choices=(TeamColor.YELLOW, TeamColor.BLUE))
    ids: tuple[int, ...] = setting((1, 2), minimum=0, maximum=15)
    window: tuple[float, float] = (0.0, 1.0)
    inner: Inner = field(default_factory=lambda: Inner(sigma=2.0))
    limit: float | None = None

    def __post_init__(self) -> None:
        check(self)


def mistake(table: dict[str, Any]) -> str:
    with pytest.raises(ConfigError) as raised:
        load(Outer, table, "team.toml", prefix="outer")
    message = str(raised.value)
    assert "\n" not in message and message.startswith("team.toml: ")
    return message


def test_a_table_maps_onto_the_dataclass_and_converts_its_toml_shapes() -> None:
    data = tomllib.loads(
        'count = 4\nrate = 0\nmode = "CAREFUL"\ncolor = "Blue"\nids = [0, 15]\nwindow = [1, 2.5]\n'
        "limit = 3\n[inner]\nlow = 0.25\n"
    )
    outer = load(Outer, data)
    assert outer == Outer(
        count=4,
        rate=0.0,
        mode=Mode.CAREFUL,
        color=TeamColor.BLUE,
        ids=(0, 15),
        window=(1.0, 2.5),
        inner=Inner(sigma=2.0, low=0.25),  # merged onto the field's default, not the class's
        limit=3.0,
    )
    assert isinstance(outer.rate, float) and isinstance(outer.window[0], float)
    assert load(Outer, {}) == Outer()
    assert load(Outer, {"color": 2, "mode": "careful"}).color is TeamColor.BLUE  # by value too


@pytest.mark.parametrize(
    ("table", "text"),
    [
        ({"cuont": 1}, "outer.cuont: expected a known key (one of color, count, enabled, ids, inner, label,"),
        ({"inner": {"sigm": 1}}, "outer.inner.sigm: expected a known key (one of high, low, sigma)"),
        ({"inner": {"sigma": 0}}, "outer.inner.sigma: expected a finite number > 0, got 0"),
        ({"inner": {"sigma": math.nan}}, "outer.inner.sigma: expected a finite number > 0, got nan"),
        ({"rate": math.inf}, "outer.rate: expected a finite number in [0, 1), got inf"),
        ({"rate": 1.0}, "outer.rate: expected a finite number in [0, 1), got 1.0"),
        ({"rate": "fast"}, "outer.rate: expected a finite number in [0, 1), got 'fast'"),
        ({"rate": True}, "outer.rate: expected a finite number in [0, 1), got true"),
        ({"count": 2.0}, "outer.count: expected an integer >= 1, got 2.0"),
        ({"count": 0}, "outer.count: expected an integer >= 1, got 0"),
        ({"enabled": 1}, "outer.enabled: expected true or false, got 1"),
        ({"label": 3}, "outer.label: expected a string, got 3"),
        ({"mode": "slow"}, 'outer.mode: expected one of "fast", "careful", got \'slow\''),
        ({"color": "unknown"}, 'outer.color: expected one of "yellow", "blue", got \'unknown\''),
        ({"ids": [1, 16]}, "outer.ids[1]: expected an integer in [0, 15], got 16"),
        ({"ids": 3}, "outer.ids: expected an array (an integer in [0, 15] each), got 3"),
        ({"window": [1.0]}, "outer.window: expected an array of 2 items, got an array of 1 items"),
        ({"inner": 3}, "outer.inner: expected a table, got 3"),
        ({"inner": {"low": 0.9, "high": 0.1}}, "outer.inner.low: expected at most high 0.1, got 0.9"),
        ({"limit": 10**5000}, "outer.limit: expected a finite number, got an integer of 16610 bits"),
        ({"label": [[[]]]}, "outer.label: expected a string, got an array of 1 items"),
        ({"label": {"a": {"b": {}}}}, "outer.label: expected a string, got a table"),
        ({"a\nb": 1}, 'outer."a\\nb": expected a known key'),
    ],
)
def test_every_mistake_is_one_line_naming_the_dotted_key(table: dict[str, Any], text: str) -> None:
    assert mistake(table).startswith(f"team.toml: {text}")


def test_a_long_value_is_cut_in_the_message() -> None:
    message = mistake({"count": "x" * 10_000})
    assert len(message) < 200 and message.endswith("...'")


def test_a_required_field_is_named_when_left_out() -> None:
    with pytest.raises(
        ConfigError, match=r"^f.toml: position_sigma: expected a finite number > 0 \(required\)$"
    ):
        load(NoiseModel, {"accel_density": 1.0}, "f.toml")


def test_code_and_files_share_the_checks() -> None:
    with pytest.raises(ConfigError, match=r"^Outer: rate: expected a finite number in \[0, 1\), got 2.0$"):
        Outer(rate=2.0)
    with pytest.raises(ConfigError, match=r"^Outer: ids\[0\]: expected an integer in \[0, 15\], got -1$"):
        Outer(ids=(-1,))
    with pytest.raises(ConfigError, match=r'^Outer: color: expected one of "yellow", "blue", got "unknown"$'):
        Outer(color=TeamColor.UNKNOWN)
    with pytest.raises(ConfigError, match=r"^Outer: mode: "):
        Outer(mode="fast")  # type: ignore[arg-type]  # in code an enum is a member, not its text
    with pytest.raises(ConfigError, match=r"^Outer: inner: expected an instance of Inner"):
        Outer(inner={"sigma": 1.0})  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"^Outer: enabled: expected true or false, got 1$"):
        Outer(enabled=1)  # type: ignore[arg-type]


def test_a_setting_takes_one_bound_per_side() -> None:
    with pytest.raises(TypeError):
        setting(1.0, minimum=0.0, above=0.0)
    with pytest.raises(TypeError):
        setting(1.0, maximum=2.0, below=2.0)


def test_the_resolved_table_and_its_toml_load_back() -> None:
    outer = Outer(color=TeamColor.YELLOW, ids=(), limit=None, label='a "quoted"\nline\x7f')
    table = to_table(outer)
    assert table["color"] == "yellow" and table["mode"] == "fast" and table["ids"] == []
    assert table["inner"] == {"sigma": 2.0, "low": 0.0, "high": 1.0} and table["limit"] is None
    assert load(Outer, table) == outer
    text = to_toml(table)
    assert "limit" not in text and "[inner]" in text
    assert load(Outer, tomllib.loads(text)) == outer


# --- the tables of the input side (moved from tests/test_input_config.py) ------------------------------------

TOML = """
[tracker]
robot_lost_timeout = 0.8
reinit_detections = 4
robot_noise = { accel_density = 2.0 }

[game_state]
our_color = "Blue"
division = "B"
"""


def test_tables_map_onto_the_dataclasses() -> None:
    data = tomllib.loads(TOML)
    tracker = load(TrackerConfig, data["tracker"], prefix="tracker")
    assert (tracker.robot_lost_timeout, tracker.reinit_detections) == (0.8, 4)
    assert tracker.robot_noise.accel_density == 2.0
    assert tracker.robot_noise.position_sigma == TrackerConfig().robot_noise.position_sigma
    assert tracker.ball_noise == TrackerConfig().ball_noise
    game = load(GameStateConfig, data["game_state"], prefix="game_state")
    assert (game.our_color, game.our_name, game.division) == (TeamColor.BLUE, None, Division.B)
    assert load(TrackerConfig, {}) == TrackerConfig()


@pytest.mark.parametrize(
    ("table", "key"),
    [
        ({"robot_lost_timout": 0.5}, "tracker.robot_lost_timout"),
        ({"reinit_detections": 2.5}, "tracker.reinit_detections"),
        ({"robot_gate": "far"}, "tracker.robot_gate"),
        ({"robot_gate": -1.0}, "robot_gate"),
        ({"ball_noise": 3}, "tracker.ball_noise"),
        ({"ball_noise": {"sigma": 1.0}}, "tracker.ball_noise.sigma"),
    ],
)
def test_tracker_mistakes_name_the_key(table: dict[str, object], key: str) -> None:
    with pytest.raises(ConfigError) as raised:
        load(TrackerConfig, table, "field.toml", prefix="tracker")
    assert key in str(raised.value)


@pytest.mark.parametrize(
    ("table", "key"),
    [
        ({"our_color": "green"}, "game_state.our_color"),
        ({"our_name": "x", "our_color": "blue"}, "game_state.our_color/our_name"),
        ({}, "game_state.our_color/our_name"),
        ({"our_name": "x", "division": "C"}, "game_state.division"),
        ({"our_name": "x", "colour": "blue"}, "game_state.colour"),
        ({"our_name": "x", "we_attack_positive_x": 1}, "game_state.we_attack_positive_x"),
    ],
)
def test_game_state_mistakes_name_the_key(table: dict[str, object], key: str) -> None:
    with pytest.raises(ConfigError) as raised:
        load(GameStateConfig, table, "field.toml", prefix="game_state")
    assert str(raised.value).startswith(f"field.toml: {key}")


# --- every configuration of the project goes through it ---------------------------------------------------

CONFIGS: list[type] = [
    TrackerConfig,
    NoiseModel,
    GameStateConfig,
    SafetyConfig,
    MotionLimits,
    BaselineConfig,
    PipelineConfig,
    FirmwareConfig,
    MatchConfig,
    WorldConfig,
    CameraProfile,
    LinkFaults,
    WheelGeometry,
    ControlLimits,
]


def values(kind: Any, limits: Any) -> st.SearchStrategy[Any]:
    """Any value of ``kind`` within ``limits``, built from the same declarations the mechanism reads."""
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        (inner,) = (arg for arg in typing.get_args(kind) if arg is not type(None))
        return st.none() | values(inner, limits)
    if origin is tuple:
        args = typing.get_args(kind)
        if len(args) == 2 and args[1] is Ellipsis:
            return st.lists(values(args[0], limits), max_size=4).map(tuple)
        return st.tuples(*(values(arg, limits) for arg in args))
    if isinstance(kind, type) and issubclass(kind, Enum):
        return st.sampled_from(limits.choices if limits.choices is not None else list(kind))
    if kind is bool:
        return st.booleans()
    if kind is str:
        return st.text(st.characters(exclude_categories=["Cs"]), max_size=12)
    low = limits.minimum if limits.minimum is not None else limits.above
    high = limits.maximum if limits.maximum is not None else limits.below
    if kind is int:
        low = -(10**6) if low is None else int(low) + (limits.above is not None)
        high = 10**6 if high is None else int(high) - (limits.below is not None)
        return st.integers(low, high)
    if kind is float:
        return st.floats(
            low,
            high,
            exclude_min=limits.above is not None,
            exclude_max=limits.below is not None,
            allow_nan=False,
            allow_infinity=False,
        )
    return configs(kind)


def configs(cls: type, **fixed: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """Valid instances of ``cls``: random fields, those that break a cross-field rule left out."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: fixed.get(f.name, values(hints[f.name], limits_of(f))) for f in dataclasses.fields(cls)}

    def build(kwargs: dict[str, Any]) -> Any:
        try:
            return cls(**kwargs)
        except ConfigError:
            return None

    return st.fixed_dictionaries(fields).map(build).filter(lambda config: config is not None)


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda cls: cls.__name__)
def test_every_config_declares_only_types_the_mechanism_knows(cls: type) -> None:
    required: dict[type, object] = {
        CameraProfile: PROFILES["realistic"],
        NoiseModel: NoiseModel(position_sigma=0.003, accel_density=1.0),
        PipelineConfig: PipelineConfig(GameStateConfig(our_color=TeamColor.BLUE)),
        GameStateConfig: GameStateConfig(our_name="robostack"),
    }
    config = required[cls] if cls in required else cls()
    check(config)
    assert load(cls, to_table(config)) == config


@pytest.mark.parametrize("cls", [c for c in CONFIGS if c is not PipelineConfig], ids=lambda c: c.__name__)
@given(data=st.data())
# Drawing a valid config filters out the field combinations a cross-field rule refuses (the team file: exactly one
# of name and color); for some classes that is most draws, and the health check then failed now and then (seen
# under load). Hypothesis still fails the test (Unsatisfiable) if no valid config can be drawn at all.
@settings(suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
def test_a_resolved_config_written_as_toml_loads_to_an_equal_config(cls: type, data: st.DataObject) -> None:
    config = data.draw(configs(cls))
    assert load(cls, tomllib.loads(to_toml(to_table(config)))) == config


def test_a_rule_across_fields_shows_a_long_value_cut_too() -> None:
    with pytest.raises(ConfigError) as raised:
        load(GameStateConfig, {"our_name": " " * 10_000}, "f.toml", prefix="game_state")
    assert str(raised.value).startswith("f.toml: game_state.our_name: expected a non-empty team name, got '")
    assert len(str(raised.value)) < 200
