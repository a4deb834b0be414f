"""The fault figures on records whose answer is known (sim.fault_report.measure and FaultReport)."""

from __future__ import annotations

import pytest

from robostack.model.game import GamePhase
from robostack.model.health import Alert, AlertKind
from robostack.model.world import TeamColor
from sim.fault_report import FaultMeter, FaultReport, Figures, SpeedSample, TeamSample, measure
from sim.injection import FaultKind, InjectedFault, parse_fault

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
ROBOTS = frozenset({0, 1})
RUNNING, HALT = GamePhase.RUNNING, GamePhase.HALT


def sample(t: float, stopped: set[int], phase: GamePhase = RUNNING, tracked: bool = True) -> TeamSample:
    return TeamSample(t, ROBOTS, frozenset(stopped), phase, tracked)


TICKS = [
    sample(0.9, {0, 1}, HALT),  # before T: does not count
    sample(1.0, set()),
    sample(1.1, {0}, HALT),
    sample(1.2, {0, 1}, HALT),
    sample(1.3, {0, 1}, HALT, tracked=False),
]
SPEEDS = [
    SpeedSample(0.95, {(YELLOW, 0): 0.0, (YELLOW, 1): 0.0}),
    SpeedSample(1.05, {(YELLOW, 0): 1.0, (YELLOW, 1): 1.0}),
    SpeedSample(1.15, {(YELLOW, 0): 0.01, (YELLOW, 1): 0.5, (BLUE, 0): 2.0}),
    SpeedSample(1.25, {(YELLOW, 0): 0.04, (YELLOW, 1): 0.049, (BLUE, 0): 2.0}),  # blue is not affected
]


def figures(fault: str, end: float = 10.0, alerts: tuple[Alert, ...] = ()) -> Figures:
    return measure(
        parse_fault(fault), end=end, robots=ROBOTS, color=YELLOW, ticks=TICKS, speeds=SPEEDS, alerts=alerts
    )


def test_a_halt_measured_from_its_time_on_the_ticks_and_the_physics() -> None:
    assert figures("halt@1").as_dict() == {  # rounded to the microsecond
        "commands_stopped_after_s": 0.2,
        "robots_stopped_after_s": 0.25,
        "reported_after_s": 0.1,
        "tracked_fraction_after": 0.75,
    }


def test_nothing_after_the_window_counts() -> None:
    assert figures("halt@1", end=1.15).as_dict() == {
        "commands_stopped_after_s": None,
        "robots_stopped_after_s": None,
        "reported_after_s": 0.1,
        "tracked_fraction_after": 1.0,
    }


def test_a_dead_robot_is_the_only_one_affected_and_its_report_is_the_alert_about_it() -> None:
    alerts = (
        Alert(0.95, AlertKind.ROBOT_SILENT, True, robot_id=1),  # before T
        Alert(1.1, AlertKind.ROBOT_SILENT, True, robot_id=0),  # another robot
        Alert(1.2, AlertKind.ROBOT_SILENT, False, robot_id=1),  # a clearing, not a report
        Alert(1.3, AlertKind.ROBOT_SILENT, True, robot_id=1),
    )
    got = figures("robot-dead@1:0", alerts=alerts)
    assert got.commands_stopped_after_s == pytest.approx(0.1)  # robot 0's command is a stop at 1.1
    assert got.robots_stopped_after_s == pytest.approx(0.15)
    assert figures("robot-dead@1:1", alerts=alerts).reported_after_s == pytest.approx(0.3)


def test_an_alert_of_another_kind_is_no_report() -> None:
    alerts = (Alert(1.1, AlertKind.VISION_STALE, True), Alert(1.2, AlertKind.LINK_LOST, True))
    assert figures("tiny-geometry@1", alerts=alerts).reported_after_s is None
    assert figures("radio-outage@1:1", alerts=alerts).reported_after_s == pytest.approx(0.2)
    assert figures("radio-downlink@1:1", alerts=alerts).reported_after_s == pytest.approx(0.2)
    assert figures("vision-outage@1:1", alerts=alerts).reported_after_s == pytest.approx(0.1)


def test_a_fault_for_both_teams_reports_the_worse_team_at_the_top() -> None:
    report = FaultReport(
        InjectedFault(FaultKind.HALT, 1.0),
        {YELLOW: Figures(0.0, 1.5, 0.0, 1.0), BLUE: Figures(0.01, None, 0.0, 0.9)},
    )
    top = report.as_dict()
    assert {key: top[key] for key in ("fault", "kind", "t", "team")} == {
        "fault": "halt@1",
        "kind": "halt",
        "t": 1.0,
        "team": None,
    }
    assert (top["commands_stopped_after_s"], top["robots_stopped_after_s"]) == (0.01, None)
    assert top["tracked_fraction_after"] == 0.9
    assert top["teams"]["yellow"]["robots_stopped_after_s"] == 1.5
    assert report.summary() == (
        "fault halt@1: commands stopped after 0.010 s, robots stopped never, reported after 0.000 s, tracked 90.0%"
    )


def test_the_meter_cuts_each_window_at_the_next_fault() -> None:
    meter = FaultMeter([parse_fault("stop@1"), parse_fault("halt@1.15")], {YELLOW: ROBOTS, BLUE: ROBOTS})
    meter.ticks[YELLOW] = TICKS
    meter.ticks[BLUE] = TICKS
    meter.speeds = SPEEDS
    stop, halt = meter.figures({}, match_end=20.0)
    assert stop.teams[YELLOW] == Figures(None, None, None, 1.0)  # the STOP phase never came before 1.15
    assert halt.teams[YELLOW].commands_stopped_after_s == pytest.approx(0.05)
