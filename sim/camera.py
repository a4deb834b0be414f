"""The simulated SSL-Vision: N ceiling cameras that turn :class:`~sim.truth.Truth` into real wrapper datagrams.

Each camera sees a rectangle of the field and its run-off (tiled by :func:`tile_views`: 1 × 2 for two cameras,
2 × 2 for four), widened by ``overlap`` past every inner seam so an object near a seam is seen twice, as on a
real field. It captures at its own rate and phase, so frames of different cameras are not synchronised, and
sends every frame ``latency_s`` after capture. What a real SSL-Vision does to the truth is modelled per object
and per frame: Gaussian position and heading noise, independent drops, the ball hidden by robots (see
:func:`hidden_by_robot`), and now and then a false ball blob. Geometry is announced once a second. All
randomness comes from one ``numpy.random.default_rng(seed)``, so a seed and the same ticks give the same bytes.

Faults (``sim.injection``) act on what is sent, never on what is drawn, so the random stream and every frame
outside the fault stay as they were: :meth:`CameraSystem.silence` drops every datagram sent in a window,
:meth:`CameraSystem.spoof_clock` stamps one frame's ``t_sent`` wrong, :meth:`CameraSystem.announce` sends one
extra geometry packet.

Timing approximation: :meth:`CameraSystem.tick` is called after world steps, so a capture scheduled between two
ticks is taken from the later truth extrapolated back to the capture time with the truth's own velocities
(first order: the error is ½·a·Δt², under 0.1 mm for Δt = 2 ms at 500 Hz physics and 4 m/s² acceleration).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field, replace

import numpy as np

from robostack.errors import ConfigError
from robostack.model.world import FieldGeometry
from robostack.vision.codec import FieldLines, VisionSource, encode_detection, encode_geometry
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from sim.camera_profiles import PROFILES, CameraProfile
from sim.truth import BallTruth, RobotTruth, Truth

__all__ = ["PROFILES", "CameraProfile", "CameraStats", "CameraSystem", "CameraView", "hidden_by_robot"]

GEOMETRY_PERIOD_S = 1.0
ROBOT_HEIGHT_M = 0.15
"""The F180 cylinder's height: the top a camera sees, and what hides a ball behind it."""
ROBOT_RADIUS_M = 0.09
"""The F180 cylinder's radius: the disc that hides a ball."""
_FAR = 0.1  # m: beyond the radius by far more than any rounding of the distance


@dataclass(frozen=True, slots=True)
class CameraView:
    """One camera: its id, the rectangle it sees (vision frame, m) and where it hangs above the field."""

    camera_id: int
    x_min: float
    x_max: float
    y_min: float
    y_max: float
    height: float

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x_min + self.x_max) / 2.0, (self.y_min + self.y_max) / 2.0

    def sees(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max


@dataclass(slots=True)
class CameraStats:
    """What the cameras did, for tests: frames sent, objects seen, dropped, hidden, false balls invented."""

    frames: int = 0
    robots_seen: int = 0
    balls_seen: int = 0
    drops: int = 0
    occluded: int = 0
    false_balls: int = 0
    geometry_packets: int = 0
    silenced: int = 0  # datagrams not sent: every camera was silent (a vision outage)
    spoofed: int = 0  # frames sent with a wrong t_sent (a camera clock spoof)
    frames_by_camera: dict[int, int] = field(default_factory=dict)


def tile_views(
    geometry: FieldGeometry, cameras: int, overlap: float, height: float
) -> tuple[CameraView, ...]:
    """The field plus run-off, tiled into ``cameras`` views with overlap at every inner seam.

    One or two cameras split the length; more hang in two rows along it (4 = 2 × 2, 6 = 3 × 2, 8 = 4 × 2, as
    real SSL fields do), and an odd camera out spans the whole second row, so every point is covered.
    """
    half_x = geometry.half_length + geometry.boundary_width_goal_line
    half_y = geometry.half_width + geometry.boundary_width
    rows = 1 if cameras <= 2 else 2
    per_row = math.ceil(cameras / rows)
    views = []
    for camera_id in range(cameras):
        row, column = divmod(camera_id, per_row)
        columns = min(per_row, cameras - row * per_row)
        x0 = -half_x + 2.0 * half_x * column / columns
        x1 = -half_x + 2.0 * half_x * (column + 1) / columns if column < columns - 1 else half_x  # exact edge
        y0 = -half_y + 2.0 * half_y * row / rows
        y1 = -half_y + 2.0 * half_y * (row + 1) / rows if row < rows - 1 else half_y
        views.append(
            CameraView(
                camera_id,
                x0 - overlap if column else x0,
                x1 + overlap if column < columns - 1 else x1,
                y0 - overlap if row else y0,
                y1 + overlap if row < rows - 1 else y1,
                height,
            )
        )
    return tuple(views)


def hidden_by_robot(
    view: CameraView, bx: float, by: float, bz: float, robots: tuple[RobotTruth, ...]
) -> bool:
    """Is the ball's centre (``bz`` its height) hidden from ``view`` by a robot's top?

    The ray from the ball's centre to the camera (a pinhole above the view's centre) crosses the robots' top
    plane at one point; the ball is hidden if that point lies on a robot's disc. So a ball under a robot is
    always hidden, one at the dribbler is hidden when the camera looks over the robot's back, and a chip above
    the robots is never hidden. (Robots hiding each other are not modelled: patterns are on top.)
    """
    if bz >= ROBOT_HEIGHT_M:
        return False
    cx, cy = view.centre
    share = (ROBOT_HEIGHT_M - bz) / (view.height - bz)
    px, py = bx + (cx - bx) * share, by + (cy - by) * share
    for robot in robots:
        dx, dy = robot.x - px, robot.y - py
        # a robot 10 cm away along an axis is farther than its 9 cm radius whatever hypot rounds to: skip it cheaply
        if -_FAR < dx < _FAR and -_FAR < dy < _FAR and math.hypot(dx, dy) < ROBOT_RADIUS_M:
            return True
    return False


class CameraSystem:
    """The cameras of one field. ``tick(truth)`` after world steps; ``due(t)`` hands out what was sent by ``t``.

    Args:
        geometry: the field, tiled by the cameras and announced in the geometry packets.
        profile: noise, latency, drops and rates (:data:`PROFILES`).
        seed: seeds the one random generator (noise, drops, false balls, camera phases).
        cameras: how many cameras; default 4 for a field 10 m or longer (Division A), else 2.
        vision_epoch: the vision computer's clock at sim time 0, seconds.
    """

    def __init__(
        self,
        geometry: FieldGeometry,
        profile: CameraProfile,
        *,
        seed: int,
        cameras: int | None = None,
        vision_epoch: float = 1.7e9,
        field_lines: FieldLines = FieldLines.GRSIM,
    ) -> None:
        count = cameras if cameras is not None else (4 if geometry.length >= 10.0 else 2)
        if not 1 <= count <= 8:
            raise ConfigError("CameraSystem", "cameras", "1..8 cameras", count)
        self.geometry = geometry
        self.profile = profile
        self.vision_epoch = vision_epoch
        self.views = tile_views(geometry, count, profile.overlap_m, profile.camera_height_m)
        self.stats = CameraStats()
        self._rng = np.random.default_rng(seed)
        self.rates = tuple(profile.rate_of(camera) for camera in range(count))
        phases = self._rng.uniform(0.0, 1.0, count)
        self._phase = tuple(float(phase) / rate for phase, rate in zip(phases, self.rates, strict=True))
        self._next_frame = [0] * count
        self._next_geometry = 0
        self._outbox: list[tuple[float, int, bytes]] = []
        self._sequence = 0
        self.field_lines = field_lines
        self._geometry_bytes = encode_geometry(geometry, VisionSource.OTHER, field_lines=field_lines)
        self._silent: list[tuple[float, float]] = []  # [start, end) windows of sim time with nothing sent
        self._spoofs: list[tuple[int, float, float]] = []  # (camera, from sim time, t_sent offset s), pending

    def silence(self, start: float, end: float) -> None:
        """Send nothing (no frame, no geometry) from sim time ``start`` until ``end``: a vision outage."""
        self._silent.append((start, end))

    def spoof_clock(self, camera: int, at: float, offset_s: float) -> None:
        """The first frame of ``camera`` sent at or after sim time ``at`` says ``t_sent`` = ``t_capture`` +
        ``offset_s``, once: a vision computer's clock glitch."""
        if not 0 <= camera < len(self.views):
            raise ConfigError("CameraSystem", "camera", f"0..{len(self.views) - 1}", camera)
        self._spoofs.append((camera, at, offset_s))

    def announce(self, geometry: FieldGeometry, at: float) -> None:
        """Send one extra geometry packet announcing ``geometry`` at sim time ``at``."""
        self._send(at, encode_geometry(geometry, VisionSource.OTHER, field_lines=self.field_lines))

    def capture_time(self, camera: int, frame_number: int) -> float:
        """Sim time of a camera's frame: its phase plus whole frame periods (no drift)."""
        return self._phase[camera] + frame_number / self.rates[camera]

    def tick(self, truth: Truth) -> None:
        """Capture every frame due at or before ``truth.time`` (see the module's timing approximation)."""
        now = truth.time
        while self._next_geometry * GEOMETRY_PERIOD_S <= now:
            self._send(self._next_geometry * GEOMETRY_PERIOD_S, self._geometry_bytes)
            self.stats.geometry_packets += 1
            self._next_geometry += 1
        captures = []
        for camera in range(len(self.views)):
            while (t := self.capture_time(camera, self._next_frame[camera])) <= now + 1e-9:
                captures.append((t, camera, self._next_frame[camera]))
                self._next_frame[camera] += 1
        for t, camera, frame_number in sorted(captures):
            self._capture(self.views[camera], frame_number, t, truth)

    def due(self, t: float) -> list[bytes]:
        """Every datagram sent at or before sim time ``t`` and not yet handed out, in send order."""
        out = []
        while self._outbox and self._outbox[0][0] <= t + 1e-9:
            sent, _, datagram = heapq.heappop(self._outbox)
            if any(start <= sent < end for start, end in self._silent):
                self.stats.silenced += 1
                continue
            out.append(datagram)
        return out

    def _send(self, send_time: float, datagram: bytes) -> None:
        heapq.heappush(self._outbox, (send_time, self._sequence, datagram))
        self._sequence += 1

    def snapshot(self, truth: Truth) -> list[DetectionFrame]:
        """One frame of every camera of the field as it is now (``truth.time``), nothing queued: synchronous
        stepping (``sim.simproto_sync``). The profile's noise, drops, occlusion and false balls apply, drawn from
        the seeded generator, so the same calls give the same frames; the rates, phases and latency do not
        (``t_sent`` is ``t_capture`` + ``processing_s``). Each camera's frame numbers go on from its last frame."""
        frames = []
        for view in self.views:
            camera = view.camera_id
            frames.append(self._frame(view, self._next_frame[camera], truth.time, truth))
            self._next_frame[camera] += 1
        return frames

    def _capture(self, view: CameraView, frame_number: int, t: float, truth: Truth) -> None:
        frame = self._frame(view, frame_number, t, truth)
        profile, stats = self.profile, self.stats
        processing = profile.processing_s
        for spoof in self._spoofs:
            camera, at, offset = spoof
            if camera == view.camera_id and t + profile.latency_s >= at - 1e-9:
                self._spoofs.remove(spoof)
                processing = offset
                stats.spoofed += 1
                break
        if processing != profile.processing_s:
            frame = replace(frame, t_sent=frame.t_capture + processing)
        self._send(t + profile.latency_s, encode_detection(frame, VisionSource.OTHER))

    def _frame(self, view: CameraView, frame_number: int, t: float, truth: Truth) -> DetectionFrame:
        """What ``view`` sees at sim time ``t`` of ``truth`` (extrapolated back to it), drawn and counted."""
        profile, rng, stats = self.profile, self._rng, self.stats
        back = truth.time - t  # extrapolate the truth back to the capture time
        x_min, x_max, y_min, y_max = view.x_min, view.x_max, view.y_min, view.y_max
        drop, sigma, heading_sigma = profile.drop_probability, profile.position_sigma, profile.heading_sigma
        robots = []
        for robot in truth.robots:
            x, y = robot.x - robot.vx * back, robot.y - robot.vy * back
            if not (x_min <= x <= x_max and y_min <= y <= y_max):  # view.sees, inlined: 22 robots a frame
                continue
            if drop and rng.random() < drop:
                stats.drops += 1
                continue
            dx, dy, dtheta = self._noise(sigma, sigma, heading_sigma)
            theta = math.remainder(robot.theta - robot.omega * back + dtheta, 2.0 * math.pi)
            robots.append(
                RobotDetection(
                    robot.color, robot.id, x + dx, y + dy, theta, profile.confidence, ROBOT_HEIGHT_M
                )
            )
        balls = []
        if truth.ball is not None:
            ball = self._see_ball(view, truth.ball, back, truth.robots)
            if ball is not None:
                balls.append(ball)
        if profile.false_ball_probability and rng.random() < profile.false_ball_probability:
            stats.false_balls += 1
            fx, fy = rng.uniform(view.x_min, view.x_max), rng.uniform(view.y_min, view.y_max)
            balls.append(BallDetection(float(fx), float(fy), profile.false_ball_confidence))
        stats.frames += 1
        stats.frames_by_camera[view.camera_id] = stats.frames_by_camera.get(view.camera_id, 0) + 1
        stats.robots_seen += len(robots)
        t_capture = self.vision_epoch + t
        return DetectionFrame(
            camera_id=view.camera_id,
            frame_number=frame_number,
            t_capture=t_capture,
            t_sent=t_capture + profile.processing_s,
            balls=tuple(balls),
            robots=tuple(robots),
        )

    def _see_ball(
        self, view: CameraView, ball: BallTruth, back: float, robots: tuple[RobotTruth, ...]
    ) -> BallDetection | None:
        profile, stats = self.profile, self.stats
        x, y = ball.x - ball.vx * back, ball.y - ball.vy * back
        lowest = max(0.0, ball.z - ball.vz * back) if ball.z > 0.0 else 0.0
        centre_z = lowest + self.geometry.ball_radius
        if not view.sees(x, y):
            return None
        if hidden_by_robot(view, x, y, centre_z, robots):
            stats.occluded += 1
            return None
        if profile.drop_probability and self._rng.random() < profile.drop_probability:
            stats.drops += 1
            return None
        dx, dy, _ = self._noise(profile.position_sigma, profile.position_sigma, 0.0)
        stats.balls_seen += 1
        return BallDetection(x + dx, y + dy, profile.confidence, centre_z if lowest > 0.0 else None)

    def _noise(self, sx: float, sy: float, stheta: float) -> tuple[float, float, float]:
        """Gaussian noise scaled by the sigmas: three draws whenever any is made (the ball's heading draw is thrown
        away). Three scalar draws give the same numbers as ``normal(0, 1, 3)`` (checked in tests/sim/test_camera.py),
        for two thirds of the cost."""
        if sx == 0.0 and stheta == 0.0:
            return 0.0, 0.0, 0.0
        normal = self._rng.standard_normal
        return normal() * sx, normal() * sy, normal() * stheta
