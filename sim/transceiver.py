"""The simulated base station of one team: radio bytes in, robot firmware driven, telemetry out.

The stack cannot tell it from the field's: it opens the endpoint's ``stack_url`` with ``open_link`` and sends
the real firmware_proto frames. At every control tick the runner calls :meth:`Transceiver.tick` with the sim
time, and the transceiver

1. reads every byte (or CAN frame) the endpoint holds, without blocking;
2. passes it through the link faults (loss, extra latency, corruption before decoding, outages);
3. decodes it with firmware_proto's own decoders — ``StreamDecoder`` (COBS, CRC-32) on serial,
   ``CanAssembler`` on CAN — the decoders the C reference codec is cross-checked against, so a frame is
   accepted here exactly when a robot running the C codec accepts it;
4. hands each command to the :class:`~sim.firmware.RobotFirmware` of its robot (one per robot of this colour
   on the field, created as robots appear) and feeds the watchdogs;
5. sends each robot's telemetry at ``telemetry_hz``, echoing the seq of the last valid frame heard (a robot whose
   firmware died, :meth:`~sim.firmware.RobotFirmware.kill`, sends none).

A robot sends no telemetry before the base station heard its first valid frame: an echo of a seq the stack
never sent could otherwise be paired with a later frame of the same number and fake a round-trip time.

:meth:`Transceiver.await_frames` is for a runner that wants every transport to behave like the in-memory
cable: after the stack flushed its frame, it reads (bounded) until that frame has arrived whole, so the tick
that follows sees it whatever the kernel did with the bytes. Arrivals are counted before the faults, as the
stack's frames: a serial unit that is more than a bare delimiter, a CAN header.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from firmware_proto import (
    CanAssembler,
    CanFrame,
    Frame,
    RadioFrame,
    StreamDecoder,
    TelemetryFrame,
    can_mapping,
    frames,
)
from firmware_proto.frames import MAX_WIRE
from robostack.errors import ConfigError
from robostack.model.world import RobotKey, TeamColor
from robostack.radio.stats import RateLimitedLog
from robostack.resources import Resource
from sim.endpoints import CanEndpoint, Endpoint, SerialEndpoint, open_endpoint
from sim.faults import FaultyChannel, LinkFaults
from sim.firmware import FirmwareConfig, RobotFirmware
from sim.world import SimWorld

__all__ = ["LinkFaults", "Transceiver", "TransceiverStats", "open_endpoint"]

log = logging.getLogger(__name__)
MAX_WAITS = 1000  # waits for input per await_frames: bounded even if bytes trickle in one at a time
FrameTap = Callable[[RadioFrame, float], None]
_BARE_DELIMITER = b"\x00"


@dataclass(frozen=True)
class TransceiverStats:
    """A snapshot of what the base station saw and did (``Transceiver.stats``)."""

    bytes_received: int
    frames_received: int  # valid commands frames
    errors: Mapping[str, int]  # rejected input by firmware_proto ErrorKind (crc, cobs, ...)
    commands_dispatched: int
    unknown_robot: int  # commands for a robot of ours that is not on the field
    not_commands: int  # valid frames that are not commands (telemetry heard on the downlink)
    faults: Mapping[str, int]  # lost, corrupted, outage, delayed (sim.faults)
    telemetry_sent: int
    telemetry_blocked: int  # not sent: the link was in an outage
    watchdog_stops: int
    clamps: Mapping[str, int] = field(default_factory=dict)

    @property
    def dropped_by_fault(self) -> int:
        return self.faults.get("lost", 0) + self.faults.get("outage", 0) + self.faults.get("downlink", 0)


class _SerialSplitter:
    """Cut a byte stream into wire frames (each ending with its 0x00) so faults act per frame."""

    def __init__(self) -> None:
        self._buffer = bytearray()

    def feed(self, data: bytes) -> list[bytes]:
        if (
            not self._buffer and data and data.find(0) == len(data) - 1
        ):  # one whole unit (nearly always): as it is
            return [bytes(data)]
        self._buffer += data
        units: list[bytes] = []
        start = 0
        while (end := self._buffer.find(0, start)) >= 0:
            units.append(bytes(self._buffer[start : end + 1]))
            start = end + 1
        del self._buffer[:start]
        if len(self._buffer) > 2 * MAX_WIRE:  # garbage without delimiters: let the decoder count it
            units.append(bytes(self._buffer))
            self._buffer.clear()
        return units


class Transceiver(Resource):
    """The base station of team ``color`` on ``world``; ``endpoint`` is a spec (``open_endpoint``) or one.

    One thread uses a transceiver (the runner's). ``on_frame`` is called with every valid commands frame and
    its sim time, after faults and decoding (a tap for logs and cross-checks).
    """

    def __init__(
        self,
        world: SimWorld,
        color: TeamColor,
        *,
        endpoint: str | Endpoint,
        faults: LinkFaults = LinkFaults(),  # noqa: B008 (frozen, so one shared default is safe)
        seed: int = 0,
        firmware: FirmwareConfig = FirmwareConfig(),  # noqa: B008
        telemetry_hz: float = 50.0,
        on_frame: FrameTap | None = None,
    ) -> None:
        if not (isinstance(telemetry_hz, int | float) and math.isfinite(telemetry_hz) and telemetry_hz > 0):
            raise ConfigError("Transceiver", "telemetry_hz", "a rate > 0 (Hz)", telemetry_hz)
        color = TeamColor(color)
        if color not in (TeamColor.YELLOW, TeamColor.BLUE):
            raise ConfigError("Transceiver", "color", "YELLOW or BLUE", color)
        if not math.isclose(firmware.chip_angle, world.config.kicker.chip_angle):
            expected = f"the world kicker's chip_angle {world.config.kicker.chip_angle}"
            raise ConfigError("FirmwareConfig", "chip_angle", expected, firmware.chip_angle)
        self.world = world
        self.color = color
        self.faults = faults
        self._clean = not faults.any  # no fault can act: units go straight to the decoder
        self._in_flight = False  # units wait in the fault channel (its in_flight, as of the last tick)
        self.firmware_config = firmware
        self.endpoint: Endpoint = open_endpoint(endpoint) if isinstance(endpoint, str) else endpoint
        self._is_can = self.endpoint.carries == "can"
        self._can = cast(CanEndpoint, self.endpoint)
        self._serial = cast(SerialEndpoint, self.endpoint)
        self._rng = np.random.default_rng(seed)
        self._serial_channel: FaultyChannel[bytes] = FaultyChannel(faults, self._rng)
        self._can_channel: FaultyChannel[CanFrame] = FaultyChannel(faults, self._rng)
        self._splitter = _SerialSplitter()
        self._inbox_serial: list[bytes] = []  # wire units read from the endpoint, not yet through the faults
        self._inbox_can: list[CanFrame] = []
        self._arrived = 0  # the stack's frames read from the endpoint since it opened (before faults)
        self._stream = StreamDecoder()
        self._assembler = CanAssembler()
        self._on_frame = on_frame
        self._period = 1.0 / telemetry_hz
        self._next_telemetry: float | None = None
        self._firmware: dict[int, RobotFirmware] = {}
        self._robot_keys: tuple[RobotKey, ...] | None = None  # world.robot_keys at the last sync
        self._last_seq: int | None = None
        self._counts: Counter[str] = Counter()
        self._log = RateLimitedLog(log, lambda: self.world.time)
        self._sync_robots()

    def set_faults(self, faults: LinkFaults) -> None:
        """From now on, the link faults are ``faults`` (fault injection adds a window mid-match); what is in
        flight keeps its delivery time."""
        self.faults = faults
        self._clean = not faults.any
        self._serial_channel.faults = faults
        self._can_channel.faults = faults

    @property
    def stack_url(self) -> str:
        """What the stack passes to ``open_link`` to reach this base station."""
        return self.endpoint.stack_url

    @property
    def firmware(self) -> Mapping[int, RobotFirmware]:
        """The firmware of every robot of this colour on the field, by id."""
        return self._firmware

    @property
    def last_seq(self) -> int | None:
        """The seq of the last valid commands frame heard (``None``: none yet)."""
        return self._last_seq

    # -- the tick ----------------------------------------------------------------------------------------
    def tick(self, t: float) -> None:
        """Everything the base station and the robots do at sim time ``t``; never blocks, never raises on input."""
        if self._closed:
            return
        self._sync_robots()
        for frame in self._receive(t):
            self._dispatch(frame, t)
        for firmware in self._firmware.values():
            firmware.tick(t)
        self._send_telemetry(t)

    def await_frames(self, count: int, timeout: float = 1.0) -> bool:
        """Read the endpoint until ``count`` of the stack's frames (since it opened) have arrived whole.

        True when they have; False when no input came for ``timeout`` seconds (or after ``MAX_WAITS`` waits),
        and then the frames come in a later tick, as on a real port. What is read waits for the next
        :meth:`tick`, which puts it through the faults and the decoder at that tick's time.
        """
        self._pump()
        for _ in range(MAX_WAITS):
            if self._arrived >= count:
                return True
            if not self.endpoint.wait_readable(timeout):
                return False
            self._pump()
        return self._arrived >= count

    @property
    def frames_arrived(self) -> int:
        """The stack's frames read from the endpoint since it opened, counted before the faults."""
        return self._arrived

    @property
    def telemetry_sent(self) -> int:
        """Telemetry frames written to the endpoint so far (``stats.telemetry_sent``, without the snapshot)."""
        return self._counts["telemetry"]

    def _pump(self) -> None:
        """Move what the endpoint holds into the inbox, counting the stack's frames as they complete."""
        if self._is_can:
            can_frames = self._can.read()
            self._counts["bytes"] += sum(len(f.data) for f in can_frames)
            self._arrived += sum(1 for f in can_frames if f.arbitration_id == can_mapping.HEADER_ID)
            self._inbox_can += can_frames
            return
        data = self._serial.read()
        if not data:
            return
        self._counts["bytes"] += len(data)
        units = self._splitter.feed(data)
        # a unit of one byte is a bare 0x00, which only ends a partial frame (every other unit is longer)
        self._arrived += len(units) - units.count(_BARE_DELIMITER)
        self._inbox_serial += units

    def _receive(self, t: float) -> list[Frame]:
        self._pump()
        # a clean link with nothing in flight has nothing to delay or damage: what came in is decoded as it is
        direct = self._clean and not self._in_flight
        if self._is_can:
            can_frames, self._inbox_can = self._inbox_can, []
            if direct:
                return self._assembler.feed(can_frames) if can_frames else []
            self._can_channel.send(can_frames, t)
            delivered_can = self._can_channel.deliver(t)
            self._in_flight = self._can_channel.in_flight > 0
            return self._assembler.feed(delivered_can)
        units = self._inbox_serial
        if direct:
            if not units:
                return []
            self._inbox_serial = []
            return self._stream.feed(units[0] if len(units) == 1 else b"".join(units))
        self._inbox_serial = []
        self._serial_channel.send(units, t)
        delivered = self._serial_channel.deliver(t)
        self._in_flight = self._serial_channel.in_flight > 0
        return self._stream.feed(b"".join(delivered)) if delivered else []

    def _dispatch(self, frame: Frame, t: float) -> None:
        if not isinstance(frame, RadioFrame):
            self._counts["not_commands"] += 1
            return
        counts = self._counts
        counts["frames"] += 1
        self._last_seq = frame.seq
        if self._on_frame is not None:
            self._on_frame(frame, t)
        commands = frame.commands
        if not commands:  # a keep-alive refreshes every robot's watchdog (SPEC.md §4)
            for robot in self._firmware.values():
                robot.heard(t)
            return
        dispatched = 0
        for command in commands:
            firmware = self._firmware.get(command.robot_id)
            if firmware is None:
                counts["unknown_robot"] += 1
                self._log.warning(
                    "unknown_robot", "%s: command for robot %d, not on the field", self, command.robot_id
                )
                continue
            firmware.on_command(command, t)
            dispatched += 1
        counts["dispatched"] += dispatched

    def _send_telemetry(self, t: float) -> None:
        if self._next_telemetry is None:
            self._next_telemetry = t
        if t + 1e-9 < self._next_telemetry:
            return
        self._next_telemetry = max(self._next_telemetry + self._period, t)
        last_seq = self._last_seq
        if last_seq is None or not self._firmware:
            return
        if self.faults.dead(t):
            self._counts["telemetry_blocked"] += len(self._firmware)
            return
        firmware = self._firmware
        reporting = [
            firmware[rid] for rid in sorted(firmware) if not firmware[rid].dead
        ]  # the dead are silent
        if self._is_can:
            reports = [TelemetryFrame(robot.telemetry(last_seq)) for robot in reporting]
            self._can.write([c for report in reports for c in can_mapping.encode(report)])
        else:
            self._serial.write(
                frames.encode_telemetry([robot.telemetry_word(last_seq) for robot in reporting])
            )
        self._counts["telemetry"] += len(reporting)

    def _sync_robots(self) -> None:
        keys = self.world.robot_keys
        if keys == self._robot_keys:  # the robots on the field change rarely; the tick asks every time
            return
        self._robot_keys = keys
        present = {robot_id for color, robot_id in keys if color == self.color}
        for robot_id in sorted(present - self._firmware.keys()):
            self._firmware[robot_id] = RobotFirmware(self.color, robot_id, self.world, self.firmware_config)
        for robot_id in self._firmware.keys() - present:
            del self._firmware[robot_id]

    # -- statistics and shutdown ---------------------------------------------------------------------------
    @property
    def stats(self) -> TransceiverStats:
        decoder_errors = self._assembler.errors if self._is_can else self._stream.errors
        channel = self._can_channel if self._is_can else self._serial_channel
        clamps: Counter[str] = Counter()
        for firmware in self._firmware.values():
            clamps.update(firmware.clamps)
        return TransceiverStats(
            bytes_received=self._counts["bytes"],
            frames_received=self._counts["frames"],
            errors={kind.value: n for kind, n in sorted(decoder_errors.items()) if n},
            commands_dispatched=self._counts["dispatched"],
            unknown_robot=self._counts["unknown_robot"],
            not_commands=self._counts["not_commands"],
            faults=dict(channel.counts),
            telemetry_sent=self._counts["telemetry"],
            telemetry_blocked=self._counts["telemetry_blocked"],
            watchdog_stops=sum(f.watchdog_stops for f in self._firmware.values()),
            clamps=dict(clamps),
        )

    def _release(self) -> None:
        """Close the endpoint."""
        self.endpoint.close()

    def __repr__(self) -> str:
        return f"Transceiver({self.color.name}, {self.stack_url!r})"
