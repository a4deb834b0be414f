"""What ``robostack vision dump`` prints per frame: the raw camera frame, or the tracker's belief.

A *view* turns decoded camera frames into one JSON-able line, in metres, SSL-Vision frame, team colours:
``RawView`` shows the frame it was just given; ``TrackedView`` feeds a ``Tracker`` and shows its snapshot at
the receive time (cameras merged, filtered, predicted to "now"). Both are a ``FrameView``.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Protocol

from robostack.model.world import TeamColor
from robostack.vision.detections import DetectionFrame
from robostack.vision.tracker import Tracker

JsonLine = dict[str, object]
DIGITS = 6  # micrometres and microradians: finer than the float32 millimetres on the wire can tell apart


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, DIGITS)


class FrameView(Protocol):
    """Anything that takes camera frames and says what it now believes, as one dump line."""

    def update(self, frame: DetectionFrame, now: float) -> None: ...

    def line(self) -> JsonLine: ...


class RawView:
    """The last camera frame as it came: its best ball and every robot, no merging, no filtering."""

    def __init__(self) -> None:
        self._frame: DetectionFrame | None = None

    def update(self, frame: DetectionFrame, now: float) -> None:
        self._frame = frame

    def line(self) -> JsonLine:
        frame = self._frame
        if frame is None:
            return _line(None, None, ())
        ball = max(frame.balls, key=lambda candidate: candidate.confidence, default=None)
        robots = (
            (robot.color, robot.robot_id, robot.x, robot.y, robot.orientation) for robot in frame.robots
        )
        return _line(frame.t_capture, None if ball is None else (ball.x, ball.y), robots)


class TrackedView:
    """The tracker's snapshot at the receive time of the latest frame: one ball, every robot it believes in."""

    def __init__(self, tracker: Tracker) -> None:
        self.tracker = tracker
        self._now: float | None = None

    def update(self, frame: DetectionFrame, now: float) -> None:
        self.tracker.update(frame, now)
        self._now = now

    def line(self) -> JsonLine:
        if self._now is None:
            return _line(None, None, ())
        state = self.tracker.snapshot(self._now)
        ball = None if state.ball is None else (state.ball.x, state.ball.y)
        robots = ((r.color, r.id, r.x, r.y, r.theta) for _, r in sorted(state.robots.items()))
        return _line(state.t, ball, robots)


def _line(
    t: float | None,
    ball: tuple[float, float] | None,
    robots: Iterable[tuple[TeamColor, int | None, float, float, float | None]],
) -> JsonLine:
    """The one shape of a dump line, whichever view fills it: (colour, id, x, y, heading) per robot."""
    return {
        "t": t,
        "ball": None if ball is None else {"x": _round(ball[0]), "y": _round(ball[1])},
        "robots": [
            {"team": _team(color), "id": robot_id, "x": _round(x), "y": _round(y), "theta": _round(theta)}
            for color, robot_id, x, y, theta in robots
        ],
    }


def _team(color: TeamColor) -> str:
    return "yellow" if color is TeamColor.YELLOW else "blue"


def text_line(line: JsonLine) -> str:
    """A compact human reading of a dump line."""
    ball = line["ball"]
    parts = [f"t={line['t']:.3f}" if isinstance(line["t"], float) else "t=-"]
    parts.append(f"ball=({ball['x']:+.3f},{ball['y']:+.3f})" if isinstance(ball, dict) else "ball=-")
    robots = line["robots"]
    for robot in robots if isinstance(robots, list) else []:
        theta = robot["theta"]
        heading = f",{theta:+.2f}" if isinstance(theta, float) else ""
        ident = "?" if robot["id"] is None else robot["id"]
        parts.append(f"{robot['team'][0].upper()}{ident}=({robot['x']:+.3f},{robot['y']:+.3f}{heading})")
    parts.append(f"rejected={line.get('rejected', 0)}")
    return " ".join(parts)
