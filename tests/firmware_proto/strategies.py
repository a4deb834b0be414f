"""Hypothesis strategies for every wire record, shared by the codec and link tests."""

from __future__ import annotations

from hypothesis import strategies as st

from firmware_proto import Kick, RadioFrame, RobotCommand, RobotFault, Telemetry, TelemetryFrame


def _bounded(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def commands(robot_id: st.SearchStrategy[int] | None = None) -> st.SearchStrategy[RobotCommand]:
    return st.builds(
        RobotCommand,
        robot_id=robot_id if robot_id is not None else st.integers(0, 15),
        vx=_bounded(-5.0, 5.0),
        vy=_bounded(-5.0, 5.0),
        omega=_bounded(-30.0, 30.0),
        kick=st.sampled_from(Kick),
        kick_speed=_bounded(0.0, 6.5),
        dribbler=_bounded(0.0, 1.0),
        stop=st.booleans(),
        estop=st.booleans(),
    )


@st.composite
def radio_frames(draw: st.DrawFn, max_commands: int = 16) -> RadioFrame:
    ids = draw(st.lists(st.integers(0, 15), unique=True, max_size=max_commands))
    return RadioFrame(
        draw(st.integers(0, 0xFFFF)), tuple(draw(commands(st.just(robot_id))) for robot_id in ids)
    )


telemetry = st.builds(
    Telemetry,
    robot_id=st.integers(0, 15),
    seq_echo=st.integers(0, 0xFFFF),
    battery=_bounded(0.0, 60.0),
    ball_in_dribbler=st.booleans(),
    kicker_charged=st.booleans(),
    faults=st.integers(0, 255).map(RobotFault),
)

telemetry_frames = telemetry.map(TelemetryFrame)
frames = st.one_of(radio_frames(), telemetry_frames)
