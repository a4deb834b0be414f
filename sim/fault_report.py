"""What the stack did about each injected fault: the figures ``robostack sim --fault`` prints.

A :class:`FaultMeter` watches an in-process match after every control tick (``InProcessMatch.step``): each
team's tick (its commands, its game phase, the robots its tracker sees) and the physics' robot speeds. At the
end :meth:`FaultMeter.figures` measures every fault of the schedule for every team it hits, with
:func:`measure`, a pure function of those records and the pipeline's alerts:

- ``commands_stopped_after_s``: the first tick at or after T where every command for the affected robots is a
  stop (a robot with no command counts as stopped), minus T;
- ``robots_stopped_after_s``: the first physics sample at or after T where every affected robot is slower than
  :data:`STOPPED_SPEED`, minus T;
- ``reported_after_s``: the first report of the fault by the stack, minus T: the game phase becoming HALT
  (``halt``, ``gc-restart``) or STOP (``stop``) in a tick, else the first raised :class:`Alert` of the kinds in
  :data:`REPORTS` (for ``robot-dead``, about that robot);
- ``tracked_fraction_after``: the share of ticks in the :data:`TRACKED_WINDOW_S` after T in which the team's
  tracked world held every robot on the field, both teams', by colour and id.

The affected robots are the team's robots, or for ``robot-dead`` the dead one. Each figure looks only within
the fault's window: from T to :data:`WINDOW_S` after the fault's end, cut at the next fault's time and at the
end of the match; a figure that did not happen in it is ``None`` (JSON null). A fault that hits both teams
(the game controller's, the cameras') is measured for each; its top-level figures are the worse of the two (the
later time, ``None`` if either never happened; the smaller fraction).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from robostack.model.game import GamePhase
from robostack.model.health import Alert, AlertKind
from robostack.model.world import TeamColor
from robostack.pipeline import Tick
from sim.injection import FaultKind, InjectedFault
from sim.truth import Truth

STOPPED_SPEED = 0.05  # m/s: a robot slower than this stands (the rules' HALT wording)
WINDOW_S = 5.0  # s after a fault's end that its figures may still happen in
TRACKED_WINDOW_S = 5.0  # s after T over which tracked_fraction_after is taken
EPSILON = 1e-9  # s: tick times are sums of periods

PHASES: dict[FaultKind, GamePhase] = {
    FaultKind.HALT: GamePhase.HALT,
    FaultKind.GC_RESTART: GamePhase.HALT,
    FaultKind.STOP: GamePhase.STOP,
}
REPORTS: dict[FaultKind, tuple[AlertKind, ...]] = {
    FaultKind.VISION_OUTAGE: (AlertKind.VISION_STALE,),
    FaultKind.RADIO_DOWNLINK: (AlertKind.DOWNLINK_LOST, AlertKind.LINK_LOST),
    FaultKind.RADIO_OUTAGE: (AlertKind.LINK_LOST,),
    FaultKind.ROBOT_DEAD: (AlertKind.ROBOT_SILENT,),
    FaultKind.TINY_GEOMETRY: (AlertKind.GEOMETRY_REFUSED,),
    FaultKind.CLOCK_SPOOF: (AlertKind.CAMERA_CLOCK,),
}
FIGURES = ("commands_stopped_after_s", "robots_stopped_after_s", "reported_after_s", "tracked_fraction_after")


@dataclass(frozen=True, slots=True)
class TeamSample:
    """One team's tick as the meter keeps it: the ids it commanded, those commanded to stop, its phase, and
    whether its world held every robot on the field."""

    t: float
    commanded: frozenset[int]
    stopped: frozenset[int]
    phase: GamePhase
    tracked: bool


@dataclass(frozen=True, slots=True)
class SpeedSample:
    """The physics at sim time ``t``: every robot's planar speed, by (colour, id)."""

    t: float
    speeds: Mapping[tuple[TeamColor, int], float]


@dataclass(frozen=True, slots=True)
class Figures:
    """What one team's stack did about one fault (see the module docstring); seconds after T, or ``None``."""

    commands_stopped_after_s: float | None
    robots_stopped_after_s: float | None
    reported_after_s: float | None
    tracked_fraction_after: float | None

    def as_dict(self) -> dict[str, float | None]:
        return {name: _rounded(getattr(self, name)) for name in FIGURES}


@dataclass(frozen=True, slots=True)
class FaultReport:
    """One injected fault and its figures for every team it hits; the top level is the worse team's."""

    fault: InjectedFault
    teams: Mapping[TeamColor, Figures]

    @property
    def worst(self) -> Figures:
        figures = list(self.teams.values())
        fractions = [f.tracked_fraction_after for f in figures]
        return Figures(
            commands_stopped_after_s=_latest(f.commands_stopped_after_s for f in figures),
            robots_stopped_after_s=_latest(f.robots_stopped_after_s for f in figures),
            reported_after_s=_latest(f.reported_after_s for f in figures),
            tracked_fraction_after=None if None in fractions else min(f for f in fractions if f is not None),
        )

    def as_dict(self) -> dict[str, Any]:
        fault = self.fault
        return {
            "fault": str(fault),
            "kind": fault.kind.value,
            "t": fault.t,
            "duration_s": fault.duration_s,
            "robot_id": fault.robot_id,
            "team": fault.team.name.lower() if fault.team is not None else None,
            **self.worst.as_dict(),
            "teams": {color.name.lower(): figures.as_dict() for color, figures in self.teams.items()},
        }

    def summary(self) -> str:
        """One line: the fault and its top-level figures."""
        worst = self.worst

        def after(value: float | None) -> str:
            return "never" if value is None else f"after {value:.3f} s"

        fraction = worst.tracked_fraction_after
        tracked = "n/a" if fraction is None else f"{fraction:.1%}"
        return (
            f"fault {self.fault}: commands stopped {after(worst.commands_stopped_after_s)}, robots stopped "
            f"{after(worst.robots_stopped_after_s)}, reported {after(worst.reported_after_s)}, tracked {tracked}"
        )


def measure(
    fault: InjectedFault,
    *,
    end: float,
    robots: frozenset[int],
    color: TeamColor,
    ticks: Sequence[TeamSample],
    speeds: Sequence[SpeedSample],
    alerts: Sequence[Alert],
) -> Figures:
    """The figures of ``fault`` for team ``color`` (its robots ``robots``) from its records, within [T, ``end``)."""
    start = fault.t
    affected = frozenset((fault.robot_id,)) if fault.robot_id is not None else robots
    inside = [tick for tick in ticks if start - EPSILON <= tick.t < end - EPSILON]
    commands = next(
        (tick.t for tick in inside if (tick.commanded & affected) <= tick.stopped),
        None,
    )
    stood = next(
        (
            sample.t
            for sample in speeds
            if start - EPSILON <= sample.t < end - EPSILON
            and all(sample.speeds.get((color, rid), 0.0) < STOPPED_SPEED for rid in affected)
        ),
        None,
    )
    phase = PHASES.get(fault.kind)
    if phase is not None:
        reported = next((tick.t for tick in inside if tick.phase is phase), None)
    else:
        kinds = REPORTS[fault.kind]
        reported = next(
            (
                alert.t
                for alert in alerts
                if alert.raised
                and alert.kind in kinds
                and start - EPSILON <= alert.t < end - EPSILON
                and (fault.robot_id is None or alert.robot_id == fault.robot_id)
            ),
            None,
        )
    window = [tick for tick in inside if tick.t < start + TRACKED_WINDOW_S - EPSILON]
    fraction = sum(tick.tracked for tick in window) / len(window) if window else None
    return Figures(
        commands_stopped_after_s=_since(commands, start),
        robots_stopped_after_s=_since(stood, start),
        reported_after_s=_since(reported, start),
        tracked_fraction_after=fraction,
    )


class FaultMeter:
    """Records a match for its faults (see the module docstring); ``observe`` after every control tick."""

    def __init__(self, faults: Sequence[InjectedFault], robot_ids: Mapping[TeamColor, Iterable[int]]) -> None:
        self.faults = tuple(sorted(faults, key=lambda fault: fault.t))
        self.robot_ids = {color: frozenset(ids) for color, ids in robot_ids.items()}
        self.ticks: dict[TeamColor, list[TeamSample]] = {color: [] for color in self.robot_ids}
        self.speeds: list[SpeedSample] = []

    def add(self, fault: InjectedFault) -> None:
        """Measure one more fault (injected mid-match)."""
        self.faults = tuple(sorted((*self.faults, fault), key=lambda known: known.t))

    def observe(self, ticks: Mapping[TeamColor, Tick], truth: Truth) -> None:
        """One control tick: each team's ``Tick`` and the physics after it (``truth``)."""
        on_field = {color: {r.id for r in truth.robots if r.color is color} for color in self.robot_ids}
        for color, tick in ticks.items():
            world = tick.world
            tracked = world is not None and all(
                ids <= {robot.id for robot in (world.ours if side is color else world.theirs)}
                for side, ids in on_field.items()
            )
            commanded = frozenset(command.robot_id for command in tick.commands)
            stopped = frozenset(command.robot_id for command in tick.commands if command.stop)
            self.ticks[color].append(TeamSample(tick.t, commanded, stopped, tick.game.phase, tracked))
        self.speeds.append(SpeedSample(truth.time, {(r.color, r.id): r.speed for r in truth.robots}))

    def figures(self, alerts: Mapping[TeamColor, Sequence[Alert]], match_end: float) -> list[FaultReport]:
        """Every fault measured for every team it hits, in time order; ``alerts`` are each team's pipeline's."""
        reports = []
        for fault in self.faults:
            later = [other.t for other in self.faults if other.t > fault.t + EPSILON]
            end = min([fault.end + WINDOW_S, match_end + EPSILON, *later])
            teams = {
                color: measure(
                    fault,
                    end=end,
                    robots=self.robot_ids[color],
                    color=color,
                    ticks=self.ticks[color],
                    speeds=self.speeds,
                    alerts=alerts.get(color, ()),
                )
                for color in fault.teams
            }
            reports.append(FaultReport(fault, teams))
        return reports


def _since(at: float | None, start: float) -> float | None:
    return None if at is None else max(0.0, at - start)


def _latest(values: Iterable[float | None]) -> float | None:
    found = list(values)
    return None if None in found else max(v for v in found if v is not None)


def _rounded(value: float | None) -> float | None:
    return None if value is None else round(value, 6)
