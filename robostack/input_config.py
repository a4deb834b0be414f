"""The input side's configuration from TOML tables: ``[tracker]`` and ``[game_state]``.

Configuration is explicit (shared/DESIGN.md, STYLE §7): a table maps one to one onto the dataclass, an unknown
key or a value of the wrong type is a :class:`~robostack.errors.ConfigError` naming the file, the key and what
was expected, and everything left out keeps the dataclass default.

.. code-block:: toml

    [tracker]
    robot_lost_timeout = 0.5
    robot_noise = { position_sigma = 0.003, accel_density = 0.5 }

    [game_state]
    our_name = "robostack"     # or: our_color = "blue"
    division = "A"
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import TeamColor
from robostack.referee.state_machine import GameStateConfig
from robostack.vision.filters import NoiseModel
from robostack.vision.tracked import TrackerConfig

_COLORS = {"yellow": TeamColor.YELLOW, "blue": TeamColor.BLUE}
_NOISES = ("robot_noise", "ball_noise")
_SCALARS: dict[str, type] = {"float": float, "int": int, "bool": bool}


def _number(value: object, source: str, key: str, kind: type) -> Any:
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(source, key, "true or false", value)
        return value
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or (kind is int and isinstance(value, float))
    ):
        raise ConfigError(source, key, "an integer" if kind is int else "a number", value)
    return kind(value)


def _fields(
    cls: type, data: Mapping[str, Any], source: str, table: str, skip: tuple[str, ...] = ()
) -> dict[str, Any]:
    # The modules use postponed annotations, so a field's type is its annotation's text.
    types = {
        field.name: _SCALARS[str(field.type)] for field in dataclasses.fields(cls) if field.name not in skip
    }
    values: dict[str, Any] = {}
    for key, value in data.items():
        if key in skip:
            continue
        if key not in types:
            raise ConfigError(source, f"{table}.{key}", f"one of {', '.join(sorted(types))}", None)
        values[key] = _number(value, source, f"{table}.{key}", types[key])
    return values


def tracker_config(data: Mapping[str, Any], source: str = "config") -> TrackerConfig:
    """A :class:`TrackerConfig` from the ``[tracker]`` table."""
    values = _fields(TrackerConfig, data, source, "tracker", skip=_NOISES)
    defaults = TrackerConfig()
    for name in _NOISES:
        if name in data:
            table = data[name]
            if not isinstance(table, Mapping):
                raise ConfigError(source, f"tracker.{name}", "a table", table)
            noise = _fields(NoiseModel, table, source, f"tracker.{name}")
            values[name] = dataclasses.replace(getattr(defaults, name), **noise)
    return TrackerConfig(**values)


def game_state_config(data: Mapping[str, Any], source: str = "config") -> GameStateConfig:
    """A :class:`GameStateConfig` from the ``[game_state]`` table."""
    allowed = {"our_color", "our_name", "division", "we_attack_positive_x"}
    for key in data:
        if key not in allowed:
            raise ConfigError(source, f"game_state.{key}", f"one of {', '.join(sorted(allowed))}", None)
    color = data.get("our_color")
    if color is not None and (not isinstance(color, str) or color.lower() not in _COLORS):
        raise ConfigError(source, "game_state.our_color", '"yellow" or "blue"', color)
    name = data.get("our_name")
    if name is not None and not isinstance(name, str):
        raise ConfigError(source, "game_state.our_name", "a team name (string)", name)
    division = data.get("division", "A")
    if division not in ("A", "B"):
        raise ConfigError(source, "game_state.division", '"A" or "B"', division)
    positive = _number(
        data.get("we_attack_positive_x", True), source, "game_state.we_attack_positive_x", bool
    )
    try:
        return GameStateConfig(
            our_color=_COLORS[color.lower()] if isinstance(color, str) else None,
            our_name=name,
            division=Division(division),
            we_attack_positive_x=positive,
        )
    except ConfigError as error:
        raise ConfigError(source, f"game_state.{error.key}", error.expected, error.got) from error
