"""Issue 10's safety targets under injected faults, measured on the whole stack as ``robostack sim --fault`` does.

Each match is a short 2v2 (seed 1) put into open play by the operator's FORCE_START at 0.5 s, with the fault at
2 s; the figures are those of ``MatchResult.faults`` (sim.fault_report). One tick is 10 ms. A target the stack
does not meet yet is marked ``xfail(strict=True)``, so that the fix that meets it has to flip the mark.
"""

from __future__ import annotations

import functools
import json

import pytest

from robostack.cli import main
from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from sim.fault_report import FaultReport
from sim.injection import parse_fault
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from sim.stack_field import StackField

TICK = 0.01
AT = 2.0  # s: when each fault strikes
EPSILON = 1e-6


@functools.cache
def measured(fault: str, after_s: float = 2.5) -> tuple[FaultReport, dict[str, int]]:
    """The report of ``fault`` on a match played until ``after_s`` past its end, and the watchdog stops."""
    injected = parse_fault(fault)
    with StackField.two_v_two(1, faults=[injected]) as field:
        field.call(RefereeCommand.FORCE_START, at=0.5)
        field.step_to(injected.end + after_s)
        (report,) = field.fault_reports()
        return report, field.match.field.watchdog_stops()


def test_halt_stops_every_command_within_one_tick_and_every_robot_within_2_s() -> None:
    report, _ = measured(f"halt@{AT}")
    for figures in report.teams.values():
        assert (
            figures.commands_stopped_after_s is not None
            and figures.commands_stopped_after_s <= TICK + EPSILON
        )
        assert figures.reported_after_s is not None and figures.reported_after_s <= TICK + EPSILON
        assert figures.robots_stopped_after_s is not None and figures.robots_stopped_after_s <= 2.0
        assert figures.tracked_fraction_after == 1.0


def test_halt_after_a_game_controller_restart_within_one_tick() -> None:
    report, _ = measured(f"gc-restart@{AT}")
    top = report.worst
    assert top.commands_stopped_after_s is not None and top.commands_stopped_after_s <= TICK + EPSILON
    assert top.robots_stopped_after_s is not None and top.robots_stopped_after_s <= 2.0


def test_halt_after_a_restart_that_keeps_its_identifier_within_one_tick() -> None:
    """The harder restart: timestamps go back by 1.7e9 s and the identifier does not tell (as from a GC that
    sends none); the stack must still take the HALT with the first packet."""
    with StackField.two_v_two(1) as field:
        field.call(RefereeCommand.FORCE_START, at=0.5)
        field.match.game_controller.restart(AT, new_identifier=False)
        field.step_to(AT + TICK)  # the last tick decided at AT, on the packet that arrived at AT
        ticks = dict(field.match.last_ticks)
    for tick in ticks.values():
        assert tick.t == pytest.approx(AT) and tick.game.phase is GamePhase.HALT
        assert tick.commands and all(command.stop for command in tick.commands)


def test_stale_vision_stops_commands_within_100_ms_and_one_tick() -> None:
    report, _ = measured(f"vision-outage@{AT}:0.5")
    top = report.worst
    assert top.commands_stopped_after_s is not None and top.commands_stopped_after_s <= 0.1 + TICK + EPSILON
    assert top.reported_after_s is not None and top.reported_after_s <= 0.1 + TICK + EPSILON


def test_a_downlink_loss_is_reported_within_half_a_second_and_the_watchdogs_stop_the_robots() -> None:
    report, watchdog_stops = measured(f"radio-downlink@{AT}:1")
    yellow = report.teams[TeamColor.YELLOW]
    assert yellow.reported_after_s is not None and yellow.reported_after_s <= 0.5
    assert yellow.robots_stopped_after_s is not None and yellow.robots_stopped_after_s <= 0.1 + TICK + 0.5
    assert watchdog_stops == {"yellow": 2, "blue": 0}


def test_one_spoofed_camera_clock_does_not_blind_the_tracker() -> None:
    report, _ = measured(f"clock-spoof@{AT}", after_s=5.0)
    top = report.worst
    assert top.tracked_fraction_after is not None and top.tracked_fraction_after >= 0.95
    assert top.reported_after_s is not None  # CAMERA_CLOCK


def test_a_tiny_geometry_is_refused_and_reported() -> None:
    report, _ = measured(f"tiny-geometry@{AT}")
    top = report.worst
    assert top.reported_after_s is not None and top.reported_after_s <= TICK + EPSILON  # GEOMETRY_REFUSED
    assert top.tracked_fraction_after == 1.0


@pytest.mark.slow
def test_stop_is_seen_within_one_tick() -> None:
    report, _ = measured(f"stop@{AT}")
    assert report.worst.reported_after_s is not None and report.worst.reported_after_s <= TICK + EPSILON


@pytest.mark.slow
def test_a_lost_link_is_reported_within_half_a_second() -> None:
    report, watchdog_stops = measured(f"radio-outage@{AT}:1")
    yellow = report.teams[TeamColor.YELLOW]
    assert yellow.reported_after_s is not None and yellow.reported_after_s <= 0.5
    assert watchdog_stops["yellow"] == 2


@pytest.mark.slow
def test_a_dead_robot_is_reported_within_half_a_second_and_comes_to_rest() -> None:
    report, _ = measured(f"robot-dead@{AT}:1")
    yellow = report.teams[TeamColor.YELLOW]
    assert yellow.reported_after_s is not None and yellow.reported_after_s <= 0.5
    assert yellow.robots_stopped_after_s is not None and yellow.robots_stopped_after_s <= 2.0


def test_sim_json_has_one_object_per_fault_with_its_figures(capsys: pytest.CaptureFixture[str]) -> None:
    argv = [
        "sim",
        "--duration",
        "2",
        "--seed",
        "1",
        "--json",
        "--fault",
        "tiny-geometry@1",
        "--fault",
        "halt@1.5",
    ]
    assert main(argv) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["watchdog_stops"] == {"yellow": 0, "blue": 0}
    tiny, halt = result["faults"]
    assert list(tiny) == [
        "fault",
        "kind",
        "t",
        "duration_s",
        "robot_id",
        "team",
        "commands_stopped_after_s",
        "robots_stopped_after_s",
        "reported_after_s",
        "tracked_fraction_after",
        "teams",
    ]
    assert (tiny["kind"], tiny["t"], halt["kind"], halt["t"]) == ("tiny-geometry", 1.0, "halt", 1.5)
    assert set(tiny["teams"]) == {"yellow", "blue"}
    assert tiny["reported_after_s"] is not None


def test_sim_text_prints_one_line_per_fault(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "--duration", "1.5", "--seed", "1", "--fault", "radio-outage@0.5:0.5/blue"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("fault ")]
    assert len(lines) == 1 and lines[0].startswith("fault radio-outage@0.5:0.5/blue: commands stopped ")


def test_the_same_seed_and_faults_play_the_same_match() -> None:
    options = MatchOptions(
        MATCHES["2v2"],
        duration_s=1.5,
        seed=2,
        inject=(parse_fault("vision-outage@0.6:0.2"), parse_fault("radio-downlink@1:0.3/blue")),
    )
    results = []
    for _ in range(2):
        with InProcessMatch(options) as match:
            results.append(match.run())
    assert results[0] == results[1] and len(results[0].faults) == 2
    assert results[0].watchdog_stops == {"yellow": 0, "blue": 2}


# The CLI's case, longer: a 20 s 2v2 with the fault at 10 s, in the kickoff's open play, on three seeds. Bounds
# on times are upper bounds (s after T), the bound on tracked_fraction_after a lower one.
ONE_TICK = TICK + EPSILON
TARGETS: dict[str, dict[str, float]] = {
    "halt@10": {"commands_stopped_after_s": ONE_TICK, "robots_stopped_after_s": 2.0},
    "gc-restart@10": {"commands_stopped_after_s": ONE_TICK, "robots_stopped_after_s": 2.0},
    "stop@10": {"reported_after_s": ONE_TICK},
    "vision-outage@10:0.5": {"commands_stopped_after_s": 0.1 + ONE_TICK, "reported_after_s": 0.1 + ONE_TICK},
    "radio-downlink@10:1": {"reported_after_s": 0.5},
    "radio-outage@10:1": {"reported_after_s": 0.5},
    "robot-dead@10:1": {"reported_after_s": 0.5, "robots_stopped_after_s": 2.0},
    "clock-spoof@10": {"tracked_fraction_after": 0.95},
    "tiny-geometry@10": {"reported_after_s": ONE_TICK},
}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("fault", sorted(TARGETS))
def test_the_targets_hold_in_a_20_s_match(fault: str, seed: int) -> None:
    options = MatchOptions(MATCHES["2v2"], duration_s=20.0, seed=seed, inject=(parse_fault(fault),))
    with InProcessMatch(options) as match:
        (report,) = match.run().faults
    for color, figures in report.teams.items():
        got = figures.as_dict()
        for name, bound in TARGETS[fault].items():
            value = got[name]
            held = value is not None and (
                value >= bound if name == "tracked_fraction_after" else value <= bound
            )
            assert held, f"{fault}, seed {seed}, {color.name.lower()}: {name} {value}, bound {bound}"
