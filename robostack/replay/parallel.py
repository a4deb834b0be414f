"""The teams of a recording replayed side by side: one forked process per team, at most ``jobs`` at once.

Each team's replay reads the file and runs a pipeline of its own; nothing is shared between two teams' replays,
so running them in separate processes gives each result exactly as one process would (a test holds them
equal) in the time of the longest. The processes are forked, so the calls travel as they are (closures over
the recording, the ordering file); the results come back pickled, and the progress of every process reaches
one callback (a progress bar's ``update``) through a queue. Nothing here reads a clock: a caller that wants
each replay's wall time measures it inside its call (the CLI does).

Not where the replays write into one recorder (``-o``): a recording is one file with one writer, so those run
one after the other (:func:`run_all` with ``jobs=1``). Where ``fork`` does not exist (Windows), the same.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import traceback
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from robostack.errors import ConfigError

T = TypeVar("T")
Progress = Callable[[int], object]
Call = Callable[[Progress | None], T]
"""One replay, told where to report its progress."""

SILENCE_S = 600  # s without a word from any worker while one is still alive: it is stuck


class ReplayWorkerError(RuntimeError):
    """A replay failed in its process; the message carries its traceback. (A ``ConfigError``, a mistake the
    command says in one line, is raised as itself.)"""


def default_jobs() -> int:
    """The cores this process may run on (its affinity where the OS tells it)."""
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity is not None else os.cpu_count() or 1


def run_all(
    calls: Sequence[Call[T]], *, progress: Progress | None = None, jobs: int | None = None
) -> list[T]:
    """Every call's result, in the calls' order; ``jobs`` processes at once (default: the cores there are).
    One call, one job, or no ``fork``: in this process, one after the other."""
    jobs = default_jobs() if jobs is None else jobs
    if jobs < 1:
        raise ValueError(f"jobs: expected at least 1, got {jobs}")
    if len(calls) < 2 or jobs == 1 or "fork" not in multiprocessing.get_all_start_methods():
        return [call(progress) for call in calls]
    return _in_processes(calls, progress, min(jobs, len(calls)))


def _child(index: int, call: Call[Any], out: Any) -> None:
    """One call in a worker: its progress, then its result on ``out``; a ``ConfigError`` (a mistake in the
    recording or the call, which the command prints as one line) as itself, any other failure as its
    traceback."""
    try:
        out.put(("done", index, call(lambda n: out.put(("progress", index, n)))))
    except ConfigError as error:
        out.put(("mistake", index, error))
    except BaseException:
        out.put(("error", index, traceback.format_exc()))


def _in_processes(calls: Sequence[Call[T]], progress: Progress | None, jobs: int) -> list[T]:
    context = multiprocessing.get_context("fork")
    out = context.Queue()
    waiting = list(enumerate(calls))
    running: dict[int, Any] = {}
    results: dict[int, T] = {}
    try:
        while waiting or running:
            while waiting and len(running) < jobs:
                index, call = waiting.pop(0)
                process = context.Process(target=_child, args=(index, call, out), daemon=True)
                process.start()
                running[index] = process
            kind, index, value = _next(out, running)
            if kind == "progress":
                if progress is not None:
                    progress(value)
            elif kind == "done":
                results[index] = value
                running.pop(index).join()
            elif kind == "mistake":
                raise value
            else:
                raise ReplayWorkerError(f"replay {index + 1} of {len(calls)} failed:\n{value}")
    finally:
        for process in running.values():
            process.kill()
            process.join()
        out.close()
    return [results[index] for index in range(len(calls))]


def _next(out: Any, running: dict[int, Any]) -> tuple[str, int, Any]:
    """The next message of any worker; an error when one died without a word or all fell silent."""
    for _ in range(SILENCE_S):
        try:
            message: tuple[str, int, Any] = out.get(timeout=1.0)
            return message
        except queue.Empty:
            dead = [index for index, process in running.items() if not process.is_alive()]
            if dead and out.empty():
                code = running[dead[0]].exitcode
                raise ReplayWorkerError(
                    f"replay {dead[0] + 1} ended without a result (exit code {code})"
                ) from None
    raise ReplayWorkerError(f"no replay answered for {SILENCE_S} s")
