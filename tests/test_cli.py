"""The top-level dispatcher: groups, help, version, unknown groups."""

from __future__ import annotations

import pytest

from robostack import __version__
from robostack.cli import GROUPS, main


def test_help_lists_every_group(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for group in GROUPS:
        assert group in out


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out


def test_unknown_group_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bogus"]) == 2
    err = capsys.readouterr().err
    assert "bogus" in err and "analyze" in err
    assert "Traceback" not in err
