"""The JSON messages of a recording, built from the model's types (schemas in :mod:`.schemas`).

Pure functions, value in, bytes out, so that the writer thread can call them (the recorder hands it the
immutable value and the function, the control loop never encodes). Floats keep full precision (``repr``),
SI units and our frame throughout, as inside the stack. A non-finite number, which JSON cannot carry, is
written as ``null``.
"""

from __future__ import annotations

import base64
import dataclasses
import json
import math
from collections.abc import Callable, Iterable, Mapping
from enum import Enum
from functools import cache
from typing import Any

from robostack.model.game import GameState
from robostack.model.health import Alert
from robostack.model.world import Ball, Robot, WorldState


def _dumps(document: object) -> bytes:
    return json.dumps(document, separators=(",", ":"), allow_nan=False).encode()


def _num(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _robot(robot: Robot, number: Callable[[float], float | None]) -> dict[str, Any]:
    return {
        "id": robot.id,
        "x": number(robot.x),
        "y": number(robot.y),
        "theta": number(robot.theta),
        "vx": number(robot.vx),
        "vy": number(robot.vy),
        "omega": number(robot.omega),
        "confidence": number(robot.confidence),
    }


def _ball(ball: Ball, number: Callable[[float], float | None]) -> dict[str, Any]:
    return {
        "x": number(ball.x),
        "y": number(ball.y),
        "z": number(ball.z),
        "vx": number(ball.vx),
        "vy": number(ball.vy),
        "vz": number(ball.vz),
        "confidence": number(ball.confidence),
    }


def _as_is(value: float) -> float:
    return value


def world_message(t: float, world: WorldState | None, game: GameState) -> bytes:
    """``/world``: the tracked world in our frame at tick time ``t`` (``tracked`` false while there is none)."""
    try:
        return _dumps(_world(t, world, game, _as_is))
    except ValueError:  # a NaN or an infinity somewhere (rare: the tracker refuses them): null it
        return _dumps(_world(t, world, game, _num))


def _world(
    t: float, world: WorldState | None, game: GameState, number: Callable[[float], float | None]
) -> dict[str, Any]:
    if world is None:
        return {
            "t": number(t),
            "tracked": False,
            "phase": game.phase.name,
            "ours": [],
            "theirs": [],
            "ball": None,
        }
    return {
        "t": number(t),
        "tracked": True,
        "phase": game.phase.name,
        "ours": [_robot(robot, number) for robot in world.ours],
        "theirs": [_robot(robot, number) for robot in world.theirs],
        "ball": None if world.ball is None else _ball(world.ball, number),
    }


def decisions_message(t: float, robots: Iterable[Any]) -> bytes:
    """``/decisions``: per robot the admissible EAs, the active one, for how long, its ψ, and on the tick an EA
    stopped being applied that EA's ψ (``handed_over``).

    ``robots`` are the pipeline's per-robot decision records (read by attribute name, so that this adapter
    does not import the decision layer).
    """
    return _dumps(
        {
            "t": _num(t),
            "robots": [
                {
                    "robot_id": robot.robot_id,
                    "admissible": list(robot.admissible),
                    "active": robot.active,
                    "active_for": _num(robot.active_for),
                    "postcondition": robot.postcondition,
                    "mission": robot.mission,
                    "ordering": robot.ordering,
                    "handed_over": getattr(robot, "handed_over", None),  # a record without it: not known
                }
                for robot in robots
            ],
        }
    )


def diagnostics_message(
    t: float,
    rejected: Mapping[str, Mapping[str, int]],
    link_state: str,
    alerts: Iterable[Alert],
    dropped: int,
    *,
    latency: Mapping[str, object] | None = None,
) -> bytes:
    """``/diagnostics``: rejected-input counters by source, the link state, new alerts, the recording's drops,
    and (the field daemon's) the datagram-to-radio latency since the previous one."""
    document: dict[str, Any] = {
        "t": _num(t),
        "rejected": {source: dict(counts) for source, counts in rejected.items()},
        "link_state": link_state,
        "alerts": [
            {
                "t": _num(alert.t),
                "kind": alert.kind.value,
                "raised": alert.raised,
                "robot_id": alert.robot_id,
                "detail": alert.detail,
            }
            for alert in alerts
        ],
        "recording": {"dropped": dropped},
    }
    if latency is not None:
        document["latency"] = dict(latency)
    return _dumps(document)


def radio_message(link: str, data: bytes) -> bytes:
    """``/radio/tx``, ``/radio/rx``: one frame's bytes, exact, in base64 (which needs no JSON escaping; the
    link's URL is escaped once per link: a dozen frames a tick go through here)."""
    return b'{"link":' + _json_text(link) + b',"data":"' + base64.b64encode(data) + b'"}'


def link_message(link: str, state: str, detail: str) -> bytes:
    """``/radio/link``: the pipeline's link changed to ``state`` (``open``: a new link; ``down``: none)."""
    return _dumps({"link": link, "state": state, "detail": detail})


@cache
def _json_text(text: str) -> bytes:
    return json.dumps(text).encode()


def config_message(pipeline: object, team: Mapping[str, object]) -> bytes:
    """``/config``: the resolved pipeline configuration (a dataclass) and what the caller says of the team."""
    return _dumps({"pipeline": plain(pipeline), "team": plain(team)})


def plain(value: object) -> Any:  # noqa: PLR0911 (one return per kind of value)
    """``value`` as JSON-native data: dataclasses as objects, enums by name, non-finite floats as text."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {item.name: plain(getattr(value, item.name)) for item in dataclasses.fields(value)}
    if isinstance(value, Enum):
        return value.name
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, Mapping):
        return {str(key): plain(item) for key, item in value.items()}
    if isinstance(value, list | tuple | set | frozenset):
        items = [plain(item) for item in value]
        return sorted(items, key=repr) if isinstance(value, set | frozenset) else items
    return str(value)
