"""The ``[tracker]`` and ``[game_state]`` tables: defaults, values, and mistakes named by key."""

from __future__ import annotations

import tomllib

import pytest

from robostack.errors import ConfigError
from robostack.input_config import game_state_config, tracker_config
from robostack.model.rules import Division
from robostack.model.world import TeamColor
from robostack.vision.tracked import TrackerConfig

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
    tracker = tracker_config(data["tracker"])
    assert (tracker.robot_lost_timeout, tracker.reinit_detections) == (0.8, 4)
    assert tracker.robot_noise.accel_density == 2.0
    assert tracker.robot_noise.position_sigma == TrackerConfig().robot_noise.position_sigma
    assert tracker.ball_noise == TrackerConfig().ball_noise
    game = game_state_config(data["game_state"])
    assert (game.our_color, game.our_name, game.division) == (TeamColor.BLUE, None, Division.B)
    assert tracker_config({}) == TrackerConfig()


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
        tracker_config(table, "field.toml")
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
        game_state_config(table, "field.toml")
    assert str(raised.value).startswith(f"field.toml: {key}")
