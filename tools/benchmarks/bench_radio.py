"""Radio frames: encode and decode of an 11-robot commands frame (shared/DESIGN.md §5: a small part of 10 ms).

Subject: firmware_proto, i.e. field checks and quantisation, bit packing, CRC-32 and COBS framing (and on
decoding every check of SPEC.md §7). Reference: the kind of packet SSL teams send today, one
``struct.pack("<BhhhBB")`` per robot (id, vx and vy in mm/s, omega in mrad/s, kick, dribbler) with no range
checks, no CRC, no framing and no sequence number. The ratio is what the checks and the framing cost.

The frame encode the summary reports (``radio_encode_us``, row ``radio_encode_commands``) is the stack's: the
records' words from the generated packer the converter calls (``pack_command_trusted``, the values checked
already), then ``frames.encode_commands`` (the header, CRC-32 and COBS) — what ``RadioLink.send`` hands the
port. ``frames.encode(RadioFrame)`` (row ``radio_encode``), which checks every field again and which the send
path no longer calls, is kept as the generic encoder's row.

Two more rows of the radio path (issue 12): the stack's ``Command`` → wire conversion (``WireConverter``: clamping
into the wire's ranges, a stop for a non-finite value) against building the same ``RobotCommand`` records with no
checks; and one round of telemetry (11 robots' reports encoded at the base station and read back by the stack's
``StreamDecoder``) against a ``struct.pack("<BHHB")`` report per robot with no CRC or framing.
"""

from __future__ import annotations

import struct

from firmware_proto import (
    Kick,
    RadioFrame,
    RobotCommand,
    RobotFault,
    StreamDecoder,
    Telemetry,
    TelemetryFrame,
    frames,
)
from firmware_proto.records import pack_command_trusted
from robostack.model.command import Command, KickKind
from robostack.radio.wire import WireConverter
from tools.benchmarks.harness import Comparison

ROBOTS = 11
_TEAM_PACKET = struct.Struct("<BhhhBB")
_TEAM_REPORT = struct.Struct("<BHHB")  # id, seq echo, battery mV, status bits


def _frame() -> RadioFrame:
    commands = tuple(
        RobotCommand(
            robot_id=i,
            vx=1.5 - 0.25 * i,
            vy=-0.8 + 0.13 * i,
            omega=3.0 - 0.5 * i,
            kick=Kick.FLAT if i == 9 else Kick.NONE,
            kick_speed=4.5 if i == 9 else 0.0,
            dribbler=0.6 if i == 9 else 0.0,
        )
        for i in range(ROBOTS)
    )
    return RadioFrame(4242, commands)


def _team_encode(frame: RadioFrame) -> bytes:
    return b"".join(
        _TEAM_PACKET.pack(
            c.robot_id,
            int(c.vx * 1000),
            int(c.vy * 1000),
            int(c.omega * 1000),
            int(c.kick),
            int(c.dribbler * 255),
        )
        for c in frame.commands
    )


def _team_decode(data: bytes) -> list[RobotCommand]:
    return [
        RobotCommand(robot_id, vx / 1000, vy / 1000, omega / 1000, Kick(kick), 0.0, dribbler / 255)
        for robot_id, vx, vy, omega, kick, dribbler in _TEAM_PACKET.iter_unpack(data)
    ]


def _commands() -> list[Command]:
    return [
        Command(
            i,
            1.5 - 0.25 * i,
            -0.8 + 0.13 * i,
            3.0 - 0.5 * i,
            KickKind.FLAT if i == 9 else KickKind.NONE,
            4.5 if i == 9 else 0.0,
            0.6 if i == 9 else 0.0,
        )
        for i in range(ROBOTS)
    ]


def _reports() -> list[TelemetryFrame]:
    return [
        TelemetryFrame(Telemetry(i, 4242, 16.2 - 0.01 * i, i == 9, True, RobotFault.NONE))
        for i in range(ROBOTS)
    ]


def _conversion_rows() -> list[Comparison]:
    commands = _commands()
    convert = WireConverter()
    kicks = {KickKind.NONE: Kick.NONE, KickKind.FLAT: Kick.FLAT, KickKind.CHIP: Kick.CHIP}

    def unchecked() -> list[RobotCommand]:
        return [
            RobotCommand(c.robot_id, c.vx, c.vy, c.omega, kicks[c.kick], c.kick_speed, c.dribbler)
            for c in commands
        ]

    if [convert(c) for c in commands] != unchecked():
        raise RuntimeError("WireConverter changed an in-range command")
    reports = _reports()
    decoder = StreamDecoder()

    def telemetry_round() -> object:
        return decoder.feed(b"".join(frames.encode(report) for report in reports))

    def team_round() -> object:
        data = b"".join(
            _TEAM_REPORT.pack(
                r.robot_id, r.seq_echo, int(r.battery * 1000), r.kicker_charged << 1 | r.ball_in_dribbler
            )
            for r in (report.telemetry for report in reports)
        )
        return list(_TEAM_REPORT.iter_unpack(data))

    if len(telemetry_round()) != ROBOTS:  # type: ignore[arg-type]
        raise RuntimeError("the telemetry round does not decode")

    def send_path() -> bytes:  # what the pipeline and RadioLink.send do with a tick's commands
        records, words = convert.frame(commands)
        return frames.encode_commands(7, records, words)

    def team_send() -> bytes:
        return _team_encode(RadioFrame(7, tuple(unchecked())))

    if send_path() != frames.encode(RadioFrame(7, tuple(unchecked()))):
        raise RuntimeError("the send path's bytes are not the frame's")
    return [
        Comparison(
            f"the stack's send path, {ROBOTS} robots: Command -> wire bytes",
            "WireConverter.frame + frames.encode_commands (checks, clamps, CRC, COBS)",
            send_path,
            "RobotCommand(...) built directly, then struct.pack per robot (no checks/CRC/COBS)",
            team_send,
            unit="tick",
            key="radio_send_path",
        ),
        Comparison(
            f"Command -> wire, {ROBOTS} robots",
            "WireConverter (clamp to the wire's ranges, stop on non-finite)",
            lambda: [convert(c) for c in commands],
            "RobotCommand(...) built directly, no checks",
            unchecked,
            unit="tick",
            key="radio_command_to_wire",
        ),
        Comparison(
            f"telemetry, {ROBOTS} robots (one round: encoded at the base station, decoded by the stack)",
            "firmware_proto encode + StreamDecoder.feed",
            telemetry_round,
            "struct.pack per robot, no checks/CRC/COBS",
            team_round,
            unit="round",
            key="radio_telemetry_round",
        ),
    ]


def _stack_encode(frame: RadioFrame) -> bytes:
    """``frame`` encoded as the stack sends it: each record's word from the converter's packer, then the frame."""
    words: list[int | None] = [
        pack_command_trusted(c.robot_id, c.vx, c.vy, c.omega, c.kick, c.kick_speed, c.dribbler, False, False)
        for c in frame.commands
    ]
    return frames.encode_commands(frame.seq, frame.commands, words)


def comparisons() -> list[Comparison]:
    frame = _frame()
    wire = frames.encode(frame)
    team = _team_encode(frame)
    decoder = StreamDecoder()
    if RadioFrame.unpack(frame.pack()) != frames.decode(wire) or len(_team_decode(team)) != ROBOTS:
        raise RuntimeError("the benchmark frames do not round-trip")
    if _stack_encode(frame) != wire:
        raise RuntimeError("the stack's encode does not give the frame's bytes")
    reference = "struct.pack per robot, no checks/CRC/COBS (typical SSL team packet)"
    label = f"radio frame, {ROBOTS} robots ({len(wire)} B on the wire vs {len(team)} B)"
    return [
        Comparison(
            label,
            "the stack's encode: the converter's packer per record + frames.encode_commands",
            lambda: _stack_encode(frame),
            reference,
            lambda: _team_encode(frame),
            unit="frame",
            key="radio_encode_commands",
        ),
        Comparison(
            label,
            "firmware_proto encode (frames.encode(RadioFrame): every field checked again)",
            lambda: frames.encode(frame),
            reference,
            lambda: _team_encode(frame),
            unit="frame",
            key="radio_encode",
        ),
        Comparison(
            label,
            "firmware_proto decode",
            lambda: frames.decode(wire),
            reference,
            lambda: _team_decode(team),
            unit="frame",
            key="radio_decode",
        ),
        Comparison(
            label,
            "StreamDecoder.feed (serial receive)",
            lambda: decoder.feed(wire),
            reference,
            lambda: _team_decode(team),
            unit="frame",
        ),
        *_conversion_rows(),
    ]
