"""Every error robostack raises on purpose is the same error after pickling.

A process pool (``robostack tournament --jobs 2``) carries a worker's error back pickled; ``ConfigError`` could
not be rebuilt (its ``__init__`` takes four arguments, pickling passes one), so a team file the worker refused
broke the pool (``BrokenProcessPool``) instead of saying what was wrong.
"""

from __future__ import annotations

import pickle

import pytest

from firmware_proto import ErrorKind
from robostack.core.plans import MergeLimitError
from robostack.errors import ConfigError, DecodeError, NoAdmissibleActionError
from robostack.radio.errors import LinkError, RadioFrameError
from robostack.ssllog.format import LogFormatError
from robostack.vision.errors import VisionDecodeError
from sim.errors import UnknownRobotError

ERRORS = [
    ConfigError("MatchConfig", "half_duration_s", "a finite number > 0", float("inf")),
    ConfigError("--games", "", "at least 1"),
    LogFormatError("x.log", "header", "an SSL log file", b"\x00junk"),
    DecodeError("not_protobuf", "3 bytes"),
    VisionDecodeError("non_finite", "ball.x = nan"),
    RadioFrameError("vx: out of range", ErrorKind.VALUE, "vx"),
    MergeLimitError(10, "more than 10 orderings"),
    LinkError("loop://: closed"),
    NoAdmissibleActionError("no admissible action"),
    UnknownRobotError("yellow 7"),
]


@pytest.mark.parametrize("error", ERRORS, ids=lambda error: type(error).__name__)
def test_an_error_is_the_same_error_after_pickling(error: Exception) -> None:
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is type(error)
    assert (str(copy), copy.args, vars(copy)) == (str(error), error.args, vars(error))


def test_a_config_error_keeps_its_fields() -> None:
    fields = ("team.toml", "radio.url", "a radio link URL", "xx://a")
    copy = pickle.loads(pickle.dumps(ConfigError(*fields)))
    assert (copy.source, copy.key, copy.expected, copy.got) == fields
    assert str(copy) == "team.toml: radio.url: expected a radio link URL, got 'xx://a'"
