"""The one error root of robostack, and the leaves the core raises.

The root lives in the core because the core is the bottom layer and imports nothing else of the project
(shared/DESIGN.md §3); ``robostack.errors`` re-exports it as the public home for every other layer. Each leaf
also inherits the matching builtin, so callers may catch ``ValueError`` without knowing robostack
(python-can's ``CanError`` family does the same).
"""

from __future__ import annotations

import reprlib

_SHORT = reprlib.Repr()
"""How an error message shows a wrong value: briefly, and never recursing into a deeply nested input."""
_SHORT.maxlevel, _SHORT.maxstring, _SHORT.maxother = 3, 80, 80
_SHORT.maxlist = _SHORT.maxtuple = _SHORT.maxdict = 8


class RobostackError(Exception):
    """Root of every error robostack raises on purpose.

    Each survives pickling as itself, so that a process pool (``robostack tournament``) hands a worker's error
    back: ``Exception`` pickles as ``type(*args)``, which a leaf whose ``__init__`` takes other arguments than
    its message (``ConfigError``'s four) cannot be rebuilt from, and the pool broke instead.
    """

    def __reduce__(self) -> tuple[object, ...]:
        return _rebuilt, (type(self), self.args), self.__dict__


def _rebuilt(cls: type[RobostackError], args: tuple[object, ...]) -> RobostackError:
    """The error as it was pickled, without running its ``__init__`` (its fields come back as its state)."""
    error = cls.__new__(cls, *args)
    error.args = args
    return error


class ConfigError(RobostackError, ValueError):
    """A configuration or input file is not what was expected.

    The message names the file, the key and what was expected, so a command line can print it as one line.
    """

    def __init__(self, source: str, key: str, expected: str, got: object = None) -> None:
        self.source = source
        self.key = key
        self.expected = expected
        self.got = got
        where = f"{source}: {key}" if key else source
        message = f"{where}: expected {expected}"
        if got is not None:
            message += f", got {shown(got)}"
        super().__init__(message)


class NoAdmissibleActionError(RobostackError, RuntimeError):
    """The mission does not hold and no elementary action is admissible.

    Algorithm 1 assumes the ordering is well defined: outside the mission set some precondition always
    holds. Picking an action anyway would hide a hole in the preconditions, so the policy raises instead.
    """


def shown(value: object) -> str:
    """``repr(value)``, cut short for a huge or deeply nested value (a hostile TOML file's array of arrays); a
    bool as TOML and JSON write it."""
    if isinstance(value, bool):  # as the files it comes from spell it (TOML, JSON)
        return "true" if value else "false"
    if isinstance(value, int) and value.bit_length() > 64:
        return f"an integer of {value.bit_length()} bits"
    if isinstance(value, int | float) or (isinstance(value, str) and len(value) <= 200):
        return repr(value)
    return _SHORT.repr(value)
