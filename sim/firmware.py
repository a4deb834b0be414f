"""The robot firmware model: what a robot's microcontroller does with a decoded radio command.

A :class:`RobotFirmware` sits between the base station (``sim.transceiver``) and one robot of the
:class:`~sim.world.SimWorld`. It only ever sees commands that passed the codec (CRC, ranges), exactly as a
robot running the C reference codec would, and it does what firmware_proto's SPEC.md §3.1 asks of a robot:

- **Limits.** Velocities beyond what the motors can do are clamped (planar speed with its direction kept,
  turn rate, kick speed) and each clamp is counted by kind. These are hardware limits; the rules' limits
  (speed during STOP, ball speed) are the stack's safety layer's business, not the firmware's.
- **stop / estop.** Either flag brakes the robot at once (``world.halt``: no motor latency, kicker and
  dribbler off) and the frame's other fields are ignored. An estopped robot stays stopped while estop keeps
  arriving and drives again on the first command without it.
- **Watchdog.** No valid frame for ``watchdog_s`` → ``world.halt`` once and the ``RADIO_TIMEOUT`` fault bit
  until the next valid frame. A frame counts for a robot when it commands that robot or is a keep-alive (no
  commands at all): a frame that commands only other robots does not keep this one driving.
- **Death.** :meth:`RobotFirmware.kill` (fault injection, ``robot-dead``) is a firmware that hangs at a set time:
  the robot is halted once, as its motor drivers reset and brake it, then ignores every command and sends no
  telemetry.
- **Telemetry.** Light barrier (``world.ball_at_bar``), kicker charge, a battery model and the fault bits.

Kicks: the radio's ``kick_speed`` is the ball's launch speed (for a chip the 3-D speed along the kicker's
elevation ``chip_angle``), as the model's ``Command`` takes it, so the firmware passes it on after the
limit; :meth:`FirmwareConfig.chip_distance` tells a caller where a chip at that speed first lands.

Battery model (documented so that the telemetry can be checked): a 4S LiPo whose voltage falls linearly
from ``battery_full_v`` by ``idle_drain_v_per_s`` every second and ``drive_drain_v_per_m`` per metre of
commanded travel, never below ``battery_empty_v``; ``BATTERY_LOW`` below ``battery_low_v``. The kicker
is charged ``charge_time_s`` after start-up and after every kick the firmware saw fire (a kick armed while the
light barrier sees the ball).
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from firmware_proto import Kick, RobotCommand, RobotFault, Telemetry
from firmware_proto.records import pack_telemetry_trusted
from robostack.config import check, setting
from robostack.errors import ConfigError
from robostack.model import Command, KickKind
from robostack.model.world import TeamColor
from robostack.radio.wire import kick_from_wire
from sim.world import SimWorld

WATCHDOG_EPSILON = 1e-9  # s: sim times are sums of tick periods; 0.1 must still count as 100 ms
_RADIO_TIMEOUT, _BATTERY_LOW = int(RobotFault.RADIO_TIMEOUT), int(RobotFault.BATTERY_LOW)
_KICKS = {kick: kick_from_wire(kick) for kick in Kick}


@dataclass(frozen=True, slots=True)
class FirmwareConfig:
    """One robot's firmware parameters (SI units); the same for every robot of a transceiver."""

    watchdog_s: float = setting(0.100, above=0.0)
    max_speed: float = setting(3.5, above=0.0)
    max_omega: float = setting(10.0, above=0.0)
    max_kick_speed: float = setting(6.5, above=0.0)
    chip_angle: float = setting(math.radians(45.0), above=0.0, below=math.pi / 2)
    charge_time_s: float = setting(0.2, minimum=0.0)
    battery_full_v: float = setting(16.8, above=0.0, maximum=60.0)
    battery_empty_v: float = setting(13.2, above=0.0, maximum=60.0)
    battery_low_v: float = setting(14.4, above=0.0, maximum=60.0)
    idle_drain_v_per_s: float = setting(0.0005, minimum=0.0)
    drive_drain_v_per_m: float = setting(0.002, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)
        if not self.battery_empty_v <= self.battery_low_v <= self.battery_full_v:
            raise ConfigError(
                "FirmwareConfig",
                "battery_low_v",
                "0 < battery_empty_v <= battery_low_v <= battery_full_v <= 60",
            )

    def chip_distance(self, kick_speed: float, gravity: float = 9.81) -> float:
        """Where a chip at ``kick_speed`` (3-D launch speed) first touches the ground, m (no drag)."""
        return kick_speed**2 * math.sin(2.0 * self.chip_angle) / gravity


def motor_command(command: RobotCommand, config: FirmwareConfig) -> tuple[Command, tuple[str, ...]]:
    """The motor and kicker command for a radio command, clamped to the hardware: (command, clamps).

    ``clamps`` names every limit that bit (``speed``, ``omega``, ``kick_speed``). The caller handles
    stop/estop, which ignore these fields.
    """
    clamps: tuple[str, ...] = ()
    vx, vy, omega, kick_speed = command.vx, command.vy, command.omega, command.kick_speed
    speed = math.hypot(vx, vy)
    if speed > config.max_speed:
        scale = config.max_speed / speed
        vx, vy = vx * scale, vy * scale
        clamps += ("speed",)
    if abs(omega) > config.max_omega:
        omega = math.copysign(config.max_omega, omega)
        clamps += ("omega",)
    kick = _KICKS[command.kick]  # kick_from_wire's mapping, looked up without the call
    if kick is KickKind.NONE:
        kick_speed = 0.0
    elif kick_speed > config.max_kick_speed:
        kick_speed = config.max_kick_speed
        clamps += ("kick_speed",)
    return Command(command.robot_id, vx, vy, omega, kick, kick_speed, command.dribbler), clamps


class RobotFirmware:
    """The firmware of robot ``robot_id`` of team ``color`` on ``world``; driven by the transceiver."""

    def __init__(self, color: TeamColor, robot_id: int, world: SimWorld, config: FirmwareConfig) -> None:
        if not math.isclose(config.chip_angle, world.config.kicker.chip_angle):
            raise ConfigError(
                "FirmwareConfig",
                "chip_angle",
                f"the world kicker's {world.config.kicker.chip_angle}",
                config.chip_angle,
            )
        self.color = TeamColor(color)
        self.robot_id = robot_id
        self.config = config
        self.clamps: Counter[str] = Counter()
        self.commands = 0  # valid commands applied (stop and estop included)
        self.watchdog_stops = 0  # times the watchdog halted the robot
        self._world = world
        self._boot: float | None = None
        self._last_valid: float | None = None
        self._last_tick: float | None = None
        self._timed_out = False
        self._estopped = False
        self._dead = False
        self._dies_at: float | None = None
        self._active: Command | None = None  # what the motors are doing (None: stopped by the firmware)
        self._charged_at = config.charge_time_s  # relative to boot until the first tick sets the clock
        self._battery = config.battery_full_v

    # -- what the transceiver calls ----------------------------------------------------------------------
    def on_command(self, command: RobotCommand, t: float) -> None:
        """Apply one valid command addressed to this robot, heard at sim time ``t``."""
        if self._dies_at is not None and self._dying(t):
            return
        if self._boot is None:  # heard(t), written out: this runs for every robot of every frame
            self._start(t)
        self._last_valid = t
        self._timed_out = False
        self.commands += 1
        if command.estop or command.stop:
            self._estopped = command.estop
            self._halt()
            return
        self._estopped = False
        motor, clamps = motor_command(command, self.config)
        if clamps:
            self.clamps.update(clamps)
        self._active = motor
        self._world.command(self.color, motor)

    def heard(self, t: float) -> None:
        """A valid frame that counts for this robot arrived (its command, or a keep-alive): feed the watchdog."""
        if self._dying(t):
            return
        self._start(t)
        self._last_valid = t
        self._timed_out = False

    def tick(self, t: float) -> None:
        """The firmware's main loop at sim time ``t``: the watchdog, the kicker and the battery."""
        if self._dies_at is not None and self._dying(t):
            return
        boot = self._boot if self._boot is not None else self._start(t)
        last_tick = self._last_tick
        dt = max(0.0, t - (last_tick if last_tick is not None else t))
        self._last_tick = t
        active = self._active
        # the battery model of the module docstring
        speed = math.hypot(active.vx, active.vy) if active is not None else 0.0
        config = self.config
        drop = dt * (config.idle_drain_v_per_s + speed * config.drive_drain_v_per_m)
        self._battery = max(config.battery_empty_v, self._battery - drop)
        kick_armed = active is not None and active.kick is not KickKind.NONE and self.kicker_charged(t)
        if kick_armed and self._world.ball_at_bar(self.color, self.robot_id):
            self._charged_at = t + self.config.charge_time_s
        heard_at = self._last_valid if self._last_valid is not None else boot
        if not self._timed_out and t - heard_at >= self.config.watchdog_s - WATCHDOG_EPSILON:
            self._timed_out = True
            self.watchdog_stops += 1
            self._halt()

    def telemetry(self, last_seq: int) -> Telemetry:
        """This robot's report, echoing ``last_seq`` (the last valid frame the base station heard)."""
        t = self._last_tick if self._last_tick is not None else 0.0
        return Telemetry(
            robot_id=self.robot_id,
            seq_echo=last_seq,
            battery=round(self._battery, 3),
            ball_in_dribbler=self._world.ball_at_bar(self.color, self.robot_id),
            kicker_charged=self.kicker_charged(t),
            faults=self.faults,
        )

    def telemetry_word(self, last_seq: int) -> int:
        """``telemetry(last_seq).word()``, the report as its wire word, without building the record: what the
        base station sends for every robot at the telemetry rate (the same reads, in the same order).

        Packed unchecked (``pack_telemetry_trusted``): every value is in range by construction — the id is a
        field robot's, the seq a decoded frame's, the battery between the config's empty and full (checked to be
        within the wire's 0..60 V), the flags are bools and the faults :meth:`_fault_bits`.
        """
        t = self._last_tick if self._last_tick is not None else 0.0
        return pack_telemetry_trusted(  # type: ignore[return-value]  # never None when trusted
            self.robot_id,
            last_seq,
            round(self._battery, 3),
            self._world.ball_at_bar(self.color, self.robot_id),
            self.kicker_charged(t),
            self._fault_bits(),
        )

    def kill(self, at: float) -> None:
        """The firmware hangs for good at sim time ``at`` (see the module docstring): from then on halted, deaf
        and silent."""
        self._dies_at = at if self._dies_at is None else min(at, self._dies_at)

    def _dying(self, t: float) -> bool:
        """Is the firmware dead at ``t``? Halts the robot the first time it is."""
        if not self._dead and self._dies_at is not None and t >= self._dies_at - WATCHDOG_EPSILON:
            self._halt()
            self._dead = True
        return self._dead

    # -- state -------------------------------------------------------------------------------------------
    @property
    def dead(self) -> bool:
        """Has the firmware died (:meth:`kill`) by its last tick?"""
        return self._dead

    @property
    def faults(self) -> RobotFault:
        return RobotFault(self._fault_bits())

    def _fault_bits(self) -> int:
        """The fault bits as a plain int (``RobotFault``'s own ``|`` is Python code, and this runs per report)."""
        return (_RADIO_TIMEOUT if self._timed_out else 0) | (
            _BATTERY_LOW if self._battery < self.config.battery_low_v else 0
        )

    @property
    def timed_out(self) -> bool:
        return self._timed_out

    @property
    def estopped(self) -> bool:
        return self._estopped

    @property
    def battery(self) -> float:
        """Volts, from the model in the module docstring."""
        return self._battery

    def kicker_charged(self, t: float) -> bool:
        return not self._estopped and self._boot is not None and t >= self._charged_at - WATCHDOG_EPSILON

    # -- internals ---------------------------------------------------------------------------------------
    def _start(self, t: float) -> float:
        """The boot time: the first time the firmware was ticked or heard a frame."""
        if self._boot is None:
            self._boot = t
            self._charged_at = t + self.config.charge_time_s
        return self._boot

    def _halt(self) -> None:
        self._active = None
        self._world.halt(self.color, self.robot_id)
