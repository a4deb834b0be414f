"""``robostack.model.records.fast_init``: the same records as a frozen dataclass's own ``__init__`` makes."""

from __future__ import annotations

import copy
import dataclasses
import pickle
import random
from typing import Any

import pytest

from robostack.model.command import Command
from robostack.model.records import fast_init
from robostack.model.world import Ball, Robot, Side, TeamColor
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.tracked import TrackedBall, TrackedRobot
from sim.truth import BallTruth, RobotTruth

RECORDS: tuple[type[Any], ...] = (
    BallDetection,
    RobotDetection,
    DetectionFrame,
    TrackedRobot,
    TrackedBall,
    Robot,
    Ball,
    Command,
    RobotTruth,
    BallTruth,
)


def _value(rng: random.Random, annotation: str) -> object:
    if "TeamColor" in annotation:
        return rng.choice(list(TeamColor))
    if "Side" in annotation:
        return rng.choice(list(Side))
    if "None" in annotation and rng.random() < 0.3:
        return None
    if "tuple" in annotation:
        return ()
    if annotation.startswith("int"):
        return rng.randrange(16)
    if annotation.startswith("bool"):
        return rng.random() < 0.5
    if "RobotKey" in annotation:
        return (rng.choice(list(TeamColor)), rng.randrange(16))
    if "KickEvent" in annotation:
        return None
    return rng.uniform(-10.0, 10.0)


def _as_dataclasses_makes_it(cls: type[Any], values: dict[str, object]) -> object:
    """What the dataclass's generated ``__init__`` does: ``object.__setattr__`` field by field."""
    record = object.__new__(cls)
    for f in dataclasses.fields(cls):
        object.__setattr__(record, f.name, values.get(f.name, f.default))
    return record


@pytest.mark.parametrize("cls", RECORDS, ids=lambda cls: cls.__name__)
def test_a_fast_init_record_is_the_dataclasses_record(cls: type[Any]) -> None:
    assert cls.__init__.__code__.co_filename.startswith("<fast_init")
    rng = random.Random(cls.__name__)
    fields = dataclasses.fields(cls)
    for _ in range(200):
        values = {f.name: _value(rng, str(f.type)) for f in fields}
        required = [f.name for f in fields if f.default is dataclasses.MISSING]
        given = dict(values) if rng.random() < 0.5 else {name: values[name] for name in required}
        expected = _as_dataclasses_makes_it(cls, given)
        positional = cls(*given.values())
        by_name = cls(**given)
        for record in (positional, by_name):
            assert record == expected and hash(record) == hash(expected) and repr(record) == repr(expected)
            assert pickle.loads(pickle.dumps(record)) == record == copy.deepcopy(record)
        with pytest.raises(dataclasses.FrozenInstanceError):
            positional.__setattr__(fields[0].name, values[fields[0].name])
    with pytest.raises(TypeError, match="missing"):
        cls()


def test_fast_init_refuses_what_it_would_get_wrong() -> None:
    @dataclasses.dataclass(slots=True)
    class Mutable:
        x: float

    @dataclasses.dataclass(frozen=True)
    class NoSlots:
        x: float

    @dataclasses.dataclass(frozen=True, slots=True)
    class Checked:
        x: float

        def __post_init__(self) -> None:
            pass

    @dataclasses.dataclass(frozen=True, slots=True)
    class Factory:
        x: tuple[float, ...] = dataclasses.field(default_factory=tuple)

    for cls in (Mutable, NoSlots, Checked, Factory):
        with pytest.raises(TypeError, match=cls.__name__):
            fast_init(cls)


def test_a_class_whose_init_is_not_python_code_is_left_alone() -> None:
    class Native:  # stands in for a class compiled by mypyc
        __init__ = object.__init__

    assert fast_init(Native) is Native and Native.__init__ is object.__init__
