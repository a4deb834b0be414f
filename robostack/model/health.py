"""The stack's own health: what it noticed about its inputs and its link, in one vocabulary.

The pipeline raises an :class:`Alert` when a fault begins (stale vision, a lost link, a silent robot) and
clears it when the fault ends; a one-off refusal (a geometry packet far from the configured field, a camera
clock jump) is a raised alert with no clear, at most one of each kind a while. The log of alerts is what a
daemon prints, a recording keeps and a fault-injection run measures its ``reported_after_s`` from.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class AlertKind(StrEnum):
    VISION_STALE = "vision_stale"  # no frame the tracker used for the stale-vision time: every robot stops
    LINK_LOST = "link_lost"  # nothing heard back from the link for its loss timeout
    DOWNLINK_LOST = "downlink_lost"  # telemetry flows but the robots hear nothing (RADIO_TIMEOUT, stale echo)
    ROBOT_SILENT = "robot_silent"  # one robot stopped answering
    ROBOT_FAULT = (
        "robot_fault"  # one robot reports a fault (motor, kicker, battery low, ...) in its telemetry
    )
    GEOMETRY_REFUSED = "geometry_refused"  # a geometry packet far from the configured division, not adopted
    CAMERA_CLOCK = "camera_clock"  # a camera's clock sample jumped and was not believed
    REFEREE_SILENT = "referee_silent"  # no Referee packet for a while: the game state is the last one heard


class LinkState(StrEnum):
    UNKNOWN = "unknown"  # nothing sent yet, or no link
    OK = "ok"
    DOWNLINK_LOST = "downlink_lost"
    LOST = "lost"


@dataclass(frozen=True, slots=True)
class Alert:
    """At caller time ``t`` a fault of ``kind`` began (``raised``) or ended; ``robot_id`` for one robot's."""

    t: float
    kind: AlertKind
    raised: bool
    robot_id: int | None = None
    detail: str = ""


__all__ = ["Alert", "AlertKind", "LinkState"]
