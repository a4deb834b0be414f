"""The simulator's errors: leaves of :class:`~robostack.errors.RobostackError` that also inherit the builtin."""

from __future__ import annotations

from robostack.errors import RobostackError


class SimError(RobostackError):
    """Root of the errors the simulated field raises on purpose."""


class UnknownRobotError(SimError, KeyError):
    """No robot with this colour and id is on the simulated field."""


class DuplicateRobotError(SimError, ValueError):
    """A robot with this colour and id is already on the simulated field."""


class StateError(SimError, ValueError):
    """A state to set exactly (a pose, a velocity, a ball position) that is not finite: it would poison pymunk."""


class StepError(SimError, ValueError):
    """A step that is not a whole, non-negative number of physics steps (the sim clock is fixed-rate)."""


class NotReachedError(SimError, TimeoutError):
    """A scenario's setup played the match and it did not get where the setup asked within the time given."""
