"""Fault injection on the simulated field: ``KIND@T[:D]`` parsed, and each kind doing what it says to the packets,
the radio and the robots (no stack here; tests/sim/test_fault_figures.py measures what the stack does)."""

from __future__ import annotations

import math

import pytest

from firmware_proto import RobotCommand, RobotFault, TelemetryFrame
from robostack.cli import main
from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.radio import open_link
from robostack.referee.codec import decode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage
from robostack.vision.codec import VisionPacket, decode_vision
from sim.camera import PROFILES, CameraSystem
from sim.faults import LinkFaults
from sim.game_controller import GameController, MatchConfig
from sim.injection import SPOOF_OFFSET_S, FaultKind, FaultSchedule, InjectedFault, parse_fault
from sim.runner import MATCHES, MatchOptions, SimulatedField
from sim.transceiver import Transceiver
from sim.world import SimWorld

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
HALT, STOP = RefereeCommand.HALT, RefereeCommand.STOP


# -- the parser ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "fault"),
    [
        ("halt@10", InjectedFault(FaultKind.HALT, 10.0)),
        ("stop@5", InjectedFault(FaultKind.STOP, 5.0)),
        ("gc-restart@12.5", InjectedFault(FaultKind.GC_RESTART, 12.5)),
        ("gc-restart@7.123456789", InjectedFault(FaultKind.GC_RESTART, 7.123456789)),
        ("vision-outage@10:0.5", InjectedFault(FaultKind.VISION_OUTAGE, 10.0, 0.5)),
        ("radio-downlink@8:1", InjectedFault(FaultKind.RADIO_DOWNLINK, 8.0, 1.0, team=YELLOW)),
        ("radio-outage@8:1/blue", InjectedFault(FaultKind.RADIO_OUTAGE, 8.0, 1.0, team=BLUE)),
        ("clock-spoof@6", InjectedFault(FaultKind.CLOCK_SPOOF, 6.0)),
        ("tiny-geometry@0", InjectedFault(FaultKind.TINY_GEOMETRY, 0.0)),
        ("robot-dead@9:1", InjectedFault(FaultKind.ROBOT_DEAD, 9.0, robot_id=1, team=YELLOW)),
        ("robot-dead@9:15/Yellow", InjectedFault(FaultKind.ROBOT_DEAD, 9.0, robot_id=15, team=YELLOW)),
    ],
)
def test_good_fault_strings_parse_and_print_back(text: str, fault: InjectedFault) -> None:
    assert parse_fault(text) == fault
    assert parse_fault(str(fault)) == fault


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "KIND@T[:D][/TEAM]"),
        ("halt", "KIND@T[:D][/TEAM]"),
        ("explode@3", "a fault kind of halt, stop"),
        ("halt@", "halt@T with T a sim time >= 0"),
        ("halt@-1", "halt@T with T a sim time >= 0"),
        ("halt@nan", "halt@T with T a sim time >= 0"),
        ("halt@inf", "halt@T with T a sim time >= 0"),
        ("halt@3:1", "halt@T (no value after a colon)"),
        ("halt@3/blue", "without a team"),
        ("vision-outage@3", "vision-outage@T:D with D a duration > 0"),
        ("vision-outage@3:0", "vision-outage@T:D with D a duration > 0"),
        ("vision-outage@3:-1", "vision-outage@T:D with D a duration > 0"),
        ("radio-outage@3:x", "radio-outage@T:D with D a duration > 0"),
        ("robot-dead@3", "robot-dead@T:ID with ID a robot id 0..15"),
        ("robot-dead@3:16", "robot-dead@T:ID with ID a robot id 0..15"),
        ("robot-dead@3:1.5", "robot-dead@T:ID with ID a robot id 0..15"),
        ("robot-dead@3:\u00b2", "robot-dead@T:ID with ID a robot id 0..15"),
        ("radio-downlink@3:1/green", "TEAM yellow (the default) or blue"),
    ],
)
def test_bad_fault_strings_name_the_option_the_text_and_what_was_expected(text: str, expected: str) -> None:
    with pytest.raises(ConfigError) as raised:
        parse_fault(text, "--fault")
    message = str(raised.value)
    assert message.startswith("--fault: expected ") and expected in message and repr(text) in message


def test_the_cli_refuses_a_bad_fault_with_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["sim", "--duration", "1", "--fault", "halt@soon"])
    out, err = capsys.readouterr()
    assert (stop.value.code, out) == (2, "")
    assert err.count("\n") == 1 and "--fault: expected halt@T" in err and "Traceback" not in err


def test_the_cli_refuses_a_fault_after_the_match(capsys: pytest.CaptureFixture[str]) -> None:
    """A fault that starts at or after --duration would never act, and its figures would all read "never"."""
    with pytest.raises(SystemExit) as stop:
        main(["sim", "--duration", "1", "--fault", "halt@100"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1
    assert "--fault: halt@100: expected a start before --duration 1 s, got 100" in err


def test_a_fault_needs_what_its_kind_takes() -> None:
    with pytest.raises(ConfigError, match="duration_s"):
        InjectedFault(FaultKind.HALT, 1.0, duration_s=1.0)
    with pytest.raises(ConfigError, match="team"):
        InjectedFault(FaultKind.RADIO_OUTAGE, 1.0, 1.0)
    with pytest.raises(ConfigError, match="robot_id"):
        InjectedFault(FaultKind.ROBOT_DEAD, 1.0, team=BLUE)


# -- the field with faults, no stack -------------------------------------------------------------------------
def played(
    *faults: str, until: float
) -> tuple[SimulatedField, list[tuple[float, VisionPacket | RefereeMessage]]]:
    """A 2v2 field with ``faults`` advanced to ``until``: every datagram handed out, decoded, with its time."""
    options = MatchOptions(MATCHES["2v2"], duration_s=20.0, seed=3, inject=tuple(map(parse_fault, faults)))
    field = SimulatedField(options)
    out: list[tuple[float, VisionPacket | RefereeMessage]] = []
    try:
        while field.time < until - 1e-9:
            vision, referee = field.advance()
            out += [(field.time, decode_vision(datagram)) for datagram in vision]
            out += [(field.time, decode_referee(datagram)) for datagram in referee]
    finally:
        field.close()
    return field, out


def test_during_a_vision_outage_no_vision_datagram_comes_out() -> None:
    field, out = played("vision-outage@1:0.5", until=2.0)
    seen = [t for t, packet in out if isinstance(packet, VisionPacket)]
    assert not [t for t in seen if 1.01 <= t < 1.5]  # one sent just before 1 s may still be handed out at 1 s
    assert [t for t in seen if t < 1.0] and [t for t in seen if t >= 1.5]
    assert field.cameras.stats.silenced >= 0.5 * 2 * 60  # two cameras at 60 Hz (realistic), geometry aside
    assert any(isinstance(p, RefereeMessage) for t, p in out if 1.0 <= t < 1.5)  # the referee goes on


def test_a_tiny_geometry_packet_announces_a_1_m_field_once() -> None:
    _, out = played("tiny-geometry@1.25", until=3.0)
    fields = [(t, p.geometry) for t, p in out if isinstance(p, VisionPacket) and p.geometry is not None]
    tiny = [(t, geometry) for t, geometry in fields if geometry.length < 2.0]
    assert len(tiny) == 1 and 1.25 <= tiny[0][0] < 1.26
    assert (tiny[0][1].length, tiny[0][1].width) == (1.0, 1.0)
    assert all(geometry.length == 9.0 for _, geometry in fields if geometry not in (g for _, g in tiny))


def test_a_clock_spoof_stamps_one_frame_of_camera_0_with_t_sent_099_s_after_capture() -> None:
    _, out = played("clock-spoof@1", until=2.0)
    frames = [(t, p.detection) for t, p in out if isinstance(p, VisionPacket) and p.detection is not None]
    spoofed = [(t, frame) for t, frame in frames if frame.t_sent - frame.t_capture > 0.5]
    assert len(spoofed) == 1
    t, frame = spoofed[0]
    assert frame.camera_id == 0 and t >= 1.0
    assert frame.t_sent - frame.t_capture == pytest.approx(SPOOF_OFFSET_S, abs=1e-6)
    earlier = [f for when, f in frames if f.camera_id == 0 and when < t]
    assert all(f.t_sent < frame.t_sent for f in earlier)  # the first at or after T, not a later one
    # one sent just before T is handed out at the tick at T; none after it comes before the spoofed one
    assert not [f for when, f in frames if f.camera_id == 0 and 1.005 < when < t]


def referee_after(out: list[tuple[float, VisionPacket | RefereeMessage]], t0: float) -> list[RefereeMessage]:
    return [p for t, p in out if isinstance(p, RefereeMessage) and t >= t0]


def changes(messages: list[RefereeMessage]) -> list[tuple[RefereeCommand, int]]:
    """(command, counter) each time the counter changes."""
    seen: list[tuple[RefereeCommand, int]] = []
    for message in messages:
        if not seen or seen[-1][1] != message.command_counter:
            seen.append((message.command, message.command_counter))
    return seen


def test_a_gc_restart_starts_timestamps_and_the_counter_again_with_halt_and_a_new_identifier() -> None:
    _, out = played("gc-restart@8", until=15.0)  # in play: the kickoff's NORMAL_START came at 6 s
    before = [p for t, p in out if isinstance(p, RefereeMessage) and t < 8.0]
    after = referee_after(out, 8.0)
    first = after[0]
    assert (first.command, first.command_counter) == (HALT, 0)
    assert first.packet_timestamp < 0.01 and first.command_timestamp < 0.01  # a fresh process's clock
    assert before[-1].packet_timestamp > 1e9 and before[-1].command_counter > 0
    assert first.source_identifier != before[-1].source_identifier and first.source_identifier
    assert first.stage is before[-1].stage  # the match state survives, as in the GC's state store
    # play resumes as after a halt: STOP 3 s later, FORCE_START 3 s after that, on the new clock
    assert changes(after) == [(HALT, 0), (STOP, 1), (RefereeCommand.FORCE_START, 2)]
    stop = next(p for p in after if p.command is STOP)
    assert stop.command_timestamp == pytest.approx(3.0, abs=0.02)


def test_a_halt_in_play_resumes_with_stop_then_force_start() -> None:
    _, out = played("halt@8", until=15.0)  # the kickoff's NORMAL_START came at 6 s
    commands = changes(referee_after(out, 7.0))
    assert [command for command, _ in commands] == [
        RefereeCommand.NORMAL_START,
        HALT,
        STOP,
        RefereeCommand.FORCE_START,
    ]
    halt, stop, force = (
        next(t for t, p in out if isinstance(p, RefereeMessage) and p.command is c and t > 7.0)
        for c in (HALT, STOP, RefereeCommand.FORCE_START)
    )
    assert (halt, stop, force) == pytest.approx((8.0, 11.0, 14.0), abs=0.11)


def test_a_stop_in_play_resumes_with_force_start_after_3_s() -> None:
    _, out = played("stop@7", until=10.5)
    commands = changes(referee_after(out, 6.5))
    assert [command for command, _ in commands] == [
        RefereeCommand.NORMAL_START,
        STOP,
        RefereeCommand.FORCE_START,
    ]


def test_a_fault_after_the_end_changes_nothing() -> None:
    _, plain = played(until=2.0)
    _, late = played("halt@100", "vision-outage@50:1", "clock-spoof@60", until=2.0)
    assert late == plain


# -- the radio and the robots ----------------------------------------------------------------------------------
def radio_rig(
    fault: str, until: float, *, added_at: float | None = None
) -> tuple[Transceiver, list[tuple[float, TelemetryFrame]]]:
    """Blue robots 0 and 1 driven at 1 m/s over a ``pair://`` link through ``fault``; the telemetry heard.

    The fault is armed when the base station is built or, with ``added_at``, added then, mid-run."""
    world = SimWorld(MATCHES["2v2"].geometry, seed=0)
    world.add_robot(BLUE, 0, -2.0, 0.0)
    world.add_robot(BLUE, 1, -2.0, 1.0)
    faults = FaultSchedule([parse_fault(fault)] if added_at is None else [])
    station = Transceiver(world, BLUE, endpoint="memory", faults=faults.link_faults(LinkFaults(), BLUE))
    link = open_link(station.stack_url, clock=lambda: world.time)
    heard: list[tuple[float, TelemetryFrame]] = []
    referee, cameras = (
        GameController(MatchConfig()),
        CameraSystem(world.geometry, PROFILES["realistic"], seed=0),
    )
    faults.arm(referee, cameras, {BLUE: station})
    try:
        while world.time < until - 1e-9:
            if added_at is not None and abs(world.time - added_at) < 1e-6:
                faults.add(parse_fault(fault), referee, cameras, {BLUE: station})
            link.send([RobotCommand(0, vx=1.0), RobotCommand(1, vx=1.0)])
            assert link.flush(1.0)
            station.tick(world.time)
            world.step(0.01)
            while (frame := link.recv(0.0)) is not None:
                if isinstance(frame, TelemetryFrame):
                    heard.append((world.time, frame))
    finally:
        link.close()
        station.close()
    return station, heard


def timed_out(frame: TelemetryFrame) -> bool:
    return bool(frame.telemetry.faults & RobotFault.RADIO_TIMEOUT)


@pytest.mark.parametrize("added_at", [None, 0.5])
def test_a_downlink_loss_stops_the_robots_and_they_report_radio_timeout_while_telemetry_flows(
    added_at: float | None,
) -> None:
    station, heard = radio_rig("radio-downlink@1:0.5/blue", until=2.0, added_at=added_at)
    during = [frame for t, frame in heard if 1.15 <= t < 1.5]
    assert len(during) >= 2 * 0.3 * 50 * 0.9  # two robots at 50 Hz: telemetry still flows
    assert all(timed_out(frame) for frame in during)
    assert not any(timed_out(frame) for t, frame in heard if t < 1.0 or t >= 1.6)
    stats = station.stats
    assert stats.watchdog_stops == 2 and stats.faults["downlink"] == pytest.approx(50, abs=1)
    assert stats.telemetry_blocked == 0


@pytest.mark.parametrize("added_at", [None, 0.5])
def test_a_radio_outage_silences_both_ways(added_at: float | None) -> None:
    station, heard = radio_rig("radio-outage@1:0.5/blue", until=2.0, added_at=added_at)
    assert not [t for t, _ in heard if 1.02 <= t < 1.5]
    assert station.stats.telemetry_blocked > 0 and station.stats.watchdog_stops == 2


@pytest.mark.parametrize("added_at", [None, 0.5])
def test_a_dead_robot_stops_answering_ignores_commands_and_comes_to_rest(added_at: float | None) -> None:
    station, heard = radio_rig("robot-dead@1:0/blue", until=3.0, added_at=added_at)
    assert {frame.telemetry.robot_id for t, frame in heard if t > 1.05} == {1}
    assert {frame.telemetry.robot_id for t, frame in heard if t < 1.0} == {0, 1}
    dead = station.firmware[0]
    assert dead.dead and dead.watchdog_stops == 0
    robot = station.world.truth().robot(BLUE, 0)
    assert robot is not None and robot.speed < 0.05 and not math.isclose(robot.x, -2.0)
