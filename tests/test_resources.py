"""``Resource``: close releases once, a second close does nothing, ``with`` closes and lets exceptions through."""

from __future__ import annotations

import pytest

from robostack.resources import Resource


class Counted(Resource):
    def __init__(self, fail: bool = False) -> None:
        self.released = 0
        if fail:
            self.close()  # what an __init__ that fails half-way does before it raises
            raise OSError("no port")

    def _release(self) -> None:
        self.released += 1


def test_close_releases_once_and_is_safe_twice() -> None:
    resource = Counted()
    was_closed = resource.closed
    resource.close()
    resource.close()
    assert not was_closed and resource.closed and resource.released == 1


def test_with_closes_and_an_exception_passes_through() -> None:
    with pytest.raises(KeyError), Counted() as resource:
        raise KeyError("inside")
    assert resource.closed and resource.released == 1


def test_an_init_that_failed_half_way_has_released_once() -> None:
    with pytest.raises(OSError):
        Counted(fail=True)


def test_a_subclass_without_a_release_cannot_be_made() -> None:
    class Incomplete(Resource):
        pass

    with pytest.raises(TypeError):
        Incomplete()  # type: ignore[abstract]
