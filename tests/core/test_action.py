"""ElementaryAction validates the paper's constraints: p̂ in (0, 1], Θ > 0, a name, callables."""

from __future__ import annotations

import math
from typing import Any

import pytest

from robostack.core import ElementaryAction


def make(**overrides):
    fields: dict[str, Any] = {
        "name": "shoot",
        "control_law": lambda s: "kick",
        "precondition": lambda s: True,
        "postcondition": lambda s: False,
        "p_min": 0.5,
        "nominal_duration": 1.0,
    }
    fields.update(overrides)
    return ElementaryAction(**fields)


def test_a_valid_action_keeps_its_tuple() -> None:
    action = make()
    assert (action.name, action.p_min, action.nominal_duration) == ("shoot", 0.5, 1.0)
    assert action.control_law(None) == "kick"
    assert "shoot" in repr(action)


@pytest.mark.parametrize("p", [0.0, -0.1, 1.0000001, math.nan, math.inf, True, "0.5", None])
def test_p_min_outside_the_unit_interval_is_rejected(p: object) -> None:
    with pytest.raises(ValueError, match=r"shoot\.p_min: expected a probability in \(0, 1\]"):
        make(p_min=p)


def test_p_min_of_one_is_allowed() -> None:
    assert make(p_min=1).p_min == 1.0


@pytest.mark.parametrize("theta", [0.0, -1.0, math.nan, math.inf, False])
def test_nominal_duration_must_be_positive_and_finite(theta: object) -> None:
    with pytest.raises(ValueError, match=r"shoot\.nominal_duration: expected a finite duration > 0"):
        make(nominal_duration=theta)


@pytest.mark.parametrize("name", ["", "   ", None, 3])
def test_name_must_be_a_non_empty_string(name: object) -> None:
    with pytest.raises(ValueError, match="name"):
        make(name=name)


def test_conditions_must_be_callable() -> None:
    with pytest.raises(TypeError, match=r"shoot\.precondition: expected a callable"):
        make(precondition=True)


def test_equality_is_identity() -> None:
    assert make() != make()
