"""Scenarios across the sim's wire: the stack's own adapters read what the simulated camera and referee send.

Hand-rolled loops rather than :func:`sim.scenario.run`: the harness drains the world's events itself, while here
the game controller must be their one consumer, and the camera check is an RMS over the whole run, not a
predicate at each moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from robostack.model.game import GamePhase
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, Side, TeamColor
from robostack.referee.codec import decode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from robostack.vision.codec import decode_vision
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from sim import Command, KickKind, SimWorld
from sim.camera import PROFILES, CameraProfile, CameraSystem
from sim.game_controller import GameController, MatchConfig

TICK = 0.01  # s: the control tick; the camera is ticked after every 2 ms physics step


@dataclass(frozen=True)
class TrackingRun:
    robot_rms: float
    ball_rms: float
    datagrams: int
    ball_samples: int
    tracker: Tracker


def track(profile: CameraProfile) -> TrackingRun:
    """Six robots driving, strafing and turning and a rolling ball for 4 s; camera → decode → tracker each
    tick, tracked snapshot at delivery time against the truth at that time (after 1 s to settle)."""
    geometry = FieldGeometry.division_b()
    world = SimWorld(geometry, seed=3)
    cameras = CameraSystem(geometry, profile, seed=4)
    tracker = Tracker(TrackerConfig(), geometry)
    starts = [(-3.0, -1.5), (-1.0, 1.5), (0.5, -0.5), (2.0, 1.0), (3.0, -2.0), (-2.0, 0.0)]
    for robot_id, (x, y) in enumerate(starts):
        world.add_robot(TeamColor.YELLOW if robot_id % 2 else TeamColor.BLUE, robot_id, x, y, 0.3 * robot_id)
    world.set_ball(-1.0, -2.2, vx=2.0, vy=0.4)
    robot_errors: list[float] = []
    ball_errors: list[float] = []
    decoded = 0
    for tick in range(1, 401):
        if tick % 50 == 1:  # a new command every 0.5 s
            for robot_id, key in enumerate(world.robot_keys):
                phase = tick / 50 + robot_id
                command = Command(key[1], vx=1.2 * math.cos(phase), vy=0.8 * math.sin(phase), omega=1.5)
                world.command(key[0], command)
        for _ in range(5):
            world.step(0.002)
            cameras.tick(world.truth())
        now = world.time
        for datagram in cameras.due(now):
            packet = decode_vision(datagram)
            decoded += 1
            if packet.geometry is not None:
                tracker.set_geometry(packet.geometry)
            if packet.detection is not None:
                tracker.update(packet.detection, now)
        if now < 1.0:  # the filters and the camera clocks settle
            continue
        tracked, truth = tracker.snapshot(now), world.truth()
        for robot in truth.robots:
            seen = tracked.robots.get((robot.color, robot.id))
            assert seen is not None, f"{profile.name}: {robot.color.name} {robot.id} lost at {now:.2f} s"
            robot_errors.append(math.hypot(seen.x - robot.x, seen.y - robot.y))
        if tracked.ball is not None and truth.ball is not None:
            ball_errors.append(math.hypot(tracked.ball.x - truth.ball.x, tracked.ball.y - truth.ball.y))
    rms = [float(np.sqrt(np.mean(np.square(errors)))) for errors in (robot_errors, ball_errors)]
    return TrackingRun(rms[0], rms[1], decoded, len(ball_errors), tracker)


@pytest.mark.parametrize("name", ["realistic", "harsh"])
def test_the_camera_packets_decode_with_the_vision_adapter_and_track_within_the_profiles_error(
    name: str,
) -> None:
    profile = PROFILES[name]
    floor = track(PROFILES["ideal"])  # the tracker's own lag on robots that accelerate all the time
    run = track(profile)
    # Above that floor, what the tracker cannot remove: the noise it averages (σ per axis, √2 σ in the plane),
    # and what its latency compensation misses when a robot changes its command (a ≈ 4 m/s² over latency +
    # one frame), each with a safety factor.
    noise, acceleration = profile.position_sigma * math.sqrt(2.0), 4.0
    prediction = 0.5 * acceleration * (profile.latency_s + 1.0 / profile.rate_hz) ** 2
    margin = 2.0 * noise + 4.0 * prediction
    robot_bound, ball_bound = floor.robot_rms + margin, floor.ball_rms + margin
    report = (
        f"{name}: robot RMS {run.robot_rms * 1000:.2f} mm (bound {robot_bound * 1000:.2f}, ideal "
        f"{floor.robot_rms * 1000:.2f}), ball RMS {run.ball_rms * 1000:.2f} mm (bound {ball_bound * 1000:.2f}, "
        f"ideal {floor.ball_rms * 1000:.2f})"
    )
    assert run.datagrams > 500 and run.ball_samples > 250, report
    assert run.robot_rms < robot_bound, report
    assert run.ball_rms < ball_bound, report
    assert floor.robot_rms < 0.01 and floor.ball_rms < 0.01, f"perfect cameras, tracked badly: {report}"
    tracker = run.tracker
    assert all(offset is not None for offset in tracker.camera_offsets.values()), "camera clocks learned"
    refused = {kind: count for kind, count in tracker.stats.as_dict().items() if "ball" not in kind}
    assert not refused, f"the tracker refused real-looking robot frames: {refused}"


def test_a_goal_is_counted_and_the_game_controller_restarts_with_a_kickoff_for_the_other_team() -> None:
    geometry = FieldGeometry.division_b()
    world = SimWorld(geometry, seed=5)
    config = MatchConfig(blue_team_on_positive_half=True, first_kickoff=TeamColor.YELLOW, stop_time_s=2.0)
    gc = GameController(config)
    world.add_robot(TeamColor.YELLOW, 0, 3.0, 0.0, 0.0)
    packets: list[RefereeMessage] = []
    stack = GameStateMachine(GameStateConfig(our_color=TeamColor.BLUE, division=Division.B))
    phases: list[tuple[GamePhase, Side | None]] = []
    kicked = False

    def receive(datagram: bytes) -> None:
        packets.append(decode_referee(datagram))
        stack.update(packets[-1], world.time)
        state = stack.state(world.time)
        if not phases or phases[-1] != (state.phase, state.side):
            phases.append((state.phase, state.side))

    for _ in range(round(20.0 / TICK)):
        if (
            gc.command is RefereeCommand.NORMAL_START and not kicked
        ):  # the kickoff: yellow 0 shoots at blue's +x goal
            world.set_ball(3.0 + 0.1, 0.0)
            world.command(TeamColor.YELLOW, Command(0, vx=0.3, kick=KickKind.FLAT, kick_speed=4.0))
            kicked = True
        world.step(TICK)
        gc.tick(world)
        for datagram in gc.due(world.time):
            receive(datagram)
        if gc.command_counter >= 6 and gc.command is RefereeCommand.NORMAL_START:
            world.halt(TeamColor.YELLOW, 0)
            break
    for datagram in _more(world, gc, 0.2):
        receive(datagram)
    sequence: list[RefereeCommand] = []
    for packet in packets:
        if not sequence or sequence[-1] != packet.command:
            sequence.append(packet.command)
    assert sequence == [
        RefereeCommand.HALT,
        RefereeCommand.STOP,
        RefereeCommand.PREPARE_KICKOFF_YELLOW,
        RefereeCommand.NORMAL_START,
        RefereeCommand.STOP,
        RefereeCommand.PREPARE_KICKOFF_BLUE,
        RefereeCommand.NORMAL_START,
    ], sequence
    assert phases[-3:] == [
        (GamePhase.STOP, None),
        (GamePhase.PREPARE_KICKOFF, Side.US),
        (GamePhase.KICKOFF, Side.US),
    ], f"the stack's game state (we are blue): {phases}"
    assert stack.stats.total == 0, stack.stats.as_dict()
    last = packets[-1]
    assert (last.yellow.score, last.blue.score) == (1, 0), "yellow scored into blue's goal"
    kickoff = next(packet for packet in packets if packet.command is RefereeCommand.PREPARE_KICKOFF_BLUE)
    assert kickoff.command_counter == 5, "one new command each: STOP 4, PREPARE_KICKOFF_BLUE 5"
    ball = world.truth().ball
    assert ball is not None and math.hypot(ball.x, ball.y) < 0.05, "the kickoff ball is at the centre mark"


def _more(world: SimWorld, gc: GameController, seconds: float) -> list[bytes]:
    out: list[bytes] = []
    for _ in range(round(seconds / TICK)):
        world.step(TICK)
        gc.tick(world)
        out += gc.due(world.time)
    return out
