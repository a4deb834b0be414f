"""Shared test configuration.

Hypothesis: the ``ci`` profile (chosen when CI is set) derandomises runs, so a CI failure reproduces locally
with ``HYPOTHESIS_PROFILE=ci``; the default profile explores. Warnings are errors (pyproject), so a test that
leaks an open socket, file or port fails through its ResourceWarning.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile("default", deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "default"))
