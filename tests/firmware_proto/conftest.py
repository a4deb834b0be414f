"""Compile the C reference codec once per session (``make -C firmware_proto/c``) for the cross-checks."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from robostack.radio import vectors


@pytest.fixture(scope="session")
def fwproto_binary() -> Path:
    if shutil.which("make") is None or shutil.which("cc") is None:
        pytest.fail("the C codec cross-checks need make and cc (both exist on the project machine and CI)")
    return vectors.build_c()
