"""The F180 wheel geometry: body velocity ↔ wheel speeds, the default layout and its sign convention."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.errors import ConfigError
from sim.wheels import WheelGeometry

speeds = st.floats(-5.0, 5.0)


def test_the_default_layout_is_60_and_135_degrees_clockwise_from_forward_mirrored():
    geometry = WheelGeometry()
    degrees = [round(math.degrees(a), 9) for a in geometry.angles]
    assert degrees == [60.0, 135.0, 225.0, 300.0]


def test_forward_turns_the_right_wheels_forward_and_the_left_ones_backward():
    front_right, back_right, back_left, front_left = WheelGeometry().to_wheels(1.0, 0.0, 0.0)
    assert front_right == pytest.approx(math.sin(math.radians(60)))
    assert back_right == pytest.approx(math.sin(math.radians(135)))
    assert (back_left, front_left) == pytest.approx((-back_right, -front_right))


@given(speeds, speeds, speeds)
def test_wheels_of_a_rigid_motion_give_that_motion_back(forward, left, angular):
    geometry = WheelGeometry(distance=0.07)
    back = geometry.to_body(geometry.to_wheels(forward, left, angular))
    assert back == pytest.approx((forward, left, angular), abs=1e-9)


def test_fighting_wheels_are_read_in_the_least_squares_sense():
    geometry = WheelGeometry()
    rigid = geometry.to_wheels(1.0, 0.0, 0.0)
    fighting = (rigid[0] + 0.1, rigid[1] - 0.1, rigid[2] + 0.1, rigid[3] - 0.1)
    assert geometry.to_body(fighting)[0] == pytest.approx(1.0, abs=0.1)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"distance": 0.0}, "distance"),
        ({"front_right": math.nan}, "front_right"),
        ({"front_right": 0.0, "back_right": 0.0, "back_left": 0.0, "front_left": 0.0}, "angles"),
    ],
)
def test_an_impossible_geometry_names_the_key(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        WheelGeometry(**kwargs)
