"""The new file that ``log recover`` and ``log convert`` write: refused when it is the input itself (opening it
would truncate what is to be read), and a failure to open or write it is one ``ConfigError`` naming it.

:func:`check_writable` is the same refusal before the work starts, for a file written later or on another
thread (``--record``: the recorder opens its file on its own thread, and a path it cannot open was found out
only when the match was over)."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import IO

from robostack.errors import ConfigError


def same_file(one: str, other: str) -> bool:
    """Whether the two paths name one file (``False`` when either does not exist yet): an output that would
    truncate an input is refused by every command that writes one."""
    try:
        return os.path.samefile(one, other)
    except OSError:
        return False


def write_output(source: str, output: str, write: Callable[[IO[bytes]], None], what: str) -> None:
    """Open ``output``, call ``write`` with it, close it; ``what`` names ``source`` in the refusal."""
    if same_file(source, output):
        raise ConfigError(output, "-o", f"a file other than {what}")
    try:
        with open(output, "wb") as out:
            write(out)
    except OSError as error:  # cannot be created, or a full disk while writing
        raise _unwritable(output, "-o", error) from error


def check_writable(output: str, key: str) -> None:
    """Refuse ``output`` now, as its writer would when it opens it: a ``ConfigError`` naming it and ``key``
    (the flag). Opened for appending, so an existing file is left as it was, and a new one is removed again."""
    existed = os.path.lexists(output)
    try:
        with open(output, "ab"):
            pass
    except OSError as error:
        raise _unwritable(output, key, error) from error
    if not existed:
        os.remove(output)


def _unwritable(output: str, key: str, error: OSError) -> ConfigError:
    return ConfigError(output, key, "a writable file", error.strerror or str(error))
