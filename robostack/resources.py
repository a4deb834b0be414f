"""``Resource``: how everything that holds a socket, file, port or thread is released, written once.

python-can's ``BusABC`` is the model: ``shutdown()`` is safe to call twice and the bus is a context manager.
Here the receivers, the radio link, the log reader and writer, and the sim's base stations and servers all
promise the same three things, so they share this one base instead of a copy of the same ten lines each:

- ``close()`` releases what the object holds the first time and does nothing after (safe twice, and safe
  from an ``__init__`` that failed half-way, because the flag has a class default);
- ``closed`` says whether ``close()`` has run (it turns true when closing *starts*, so a use from inside the
  release sees a closed object; the radio link narrows it to "its stop frames have replaced the queue",
  because until then a command may still go out);
- ``with obj:`` closes on the way out, and an exception passes through.

A subclass implements only :meth:`Resource._release`. The module imports nothing of the project, so the
adapters, the pipeline and the sim may all build on it (the layer test lists it next to ``input_stats``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from types import TracebackType
from typing import Self


class Resource(ABC):
    """Something that holds an OS resource until :meth:`close`; see the module docstring."""

    _closed: bool = False

    @abstractmethod
    def _release(self) -> None:
        """Let go of the socket, file, port or thread; called once, by the first :meth:`close`."""

    @property
    def closed(self) -> bool:
        return self._closed

    def close(self) -> None:
        """Release what this holds; a second call does nothing."""
        if self._closed:
            return
        self._closed = True
        self._release()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.close()
