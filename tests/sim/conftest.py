"""One local Ray instance for the tests that play on Ray (a tournament, a search): starting one costs ≈ 9 s, so
they share it. ``ray_session`` takes an instance already open as its own (as several tournaments of one
session do), so the code under test runs unchanged on it."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

JOBS = 2  # CPUs of the instance: the tests' --jobs


@pytest.fixture(scope="package")
def ray_instance() -> Iterator[Any]:
    """Ray, initialised once for tests/sim and shut down after its last test (not at the session's end: its
    processes would idle through every other package's tests)."""
    with pytest.MonkeyPatch.context() as patch:
        # A local test instance without token authentication, set before Ray is imported: Ray (2.61) reads the
        # mode at import for the client, and at start for the instance it spawns, and refuses a mismatch.
        patch.setenv("RAY_AUTH_MODE", "disabled")
        ray = pytest.importorskip("ray")
        ray.init(num_cpus=JOBS, include_dashboard=False, log_to_driver=False)
        try:
            yield ray
        finally:
            ray.shutdown()
