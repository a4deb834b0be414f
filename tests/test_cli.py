"""The top-level dispatcher: groups found as entry-point plugins, help, version, unknown and broken groups."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tomllib
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest

from robostack import __version__
from robostack.cli import ENTRY_POINT_GROUP, groups, main, summary

ROOT = Path(__file__).resolve().parent.parent


def test_help_lists_every_group(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for group in groups():
        assert group in out
    # its SUMMARY, from its source; the column is as wide as the longest group name
    assert re.search(r"^  sim +the simulated field: play an in-process match", out, re.MULTILINE)
    assert re.search(r"^  tournament +play N seeded games", out, re.MULTILINE)


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out


def test_no_group_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    """As a group without its command: the usage on stderr and exit 2 (``--help`` is the one that exits 0)."""
    assert main([]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "usage: robostack GROUP" in captured.err and "tournament" in captured.err


def test_unknown_group_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bogus"]) == 2
    err = capsys.readouterr().err
    assert "bogus" in err and "analyze" in err
    assert "Traceback" not in err


def test_every_group_registers_through_the_entry_point_group() -> None:
    """pyproject's table, the installed metadata and the group modules agree (a stale install: make venv)."""
    table = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"][ENTRY_POINT_GROUP]
    installed = {name: entry.value for name, entry in groups().items()}
    assert installed == table, "the installed entry points are stale: re-install (make venv)"
    modules = {p.stem for p in (ROOT / "robostack" / "cli").glob("*.py") if not p.stem.startswith("_")}
    assert {value.rpartition(".")[2] for value in table.values() if value.startswith("robostack.")} == modules
    assert table["sim"] == "sim.cli"
    for entry in groups().values():
        text = summary(entry)
        assert text and not text.startswith("("), f"{entry.value} needs a SUMMARY string literal: {text}"


def run_python(code: str) -> list[str]:
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True, cwd=ROOT
    ).stdout
    loaded: list[str] = json.loads(out.splitlines()[-1])
    return loaded


HEAVY = ("sim", "pymunk", "numpy", "google.protobuf", "can", "serial", "mcap", "robostack.cli.")
LOADED = f"import json, sys; print(json.dumps(sorted(m for m in sys.modules if m.startswith({HEAVY!r}))))"


def test_the_usage_listing_imports_no_group() -> None:
    code = f"from robostack.cli import main; main(['--help']); {LOADED}"
    assert run_python(code) == []


def test_a_group_imports_only_what_it_needs() -> None:
    code = f"from robostack.cli import main; main(['radio', 'vectors']); {LOADED}"
    loaded = run_python(code)
    assert "robostack.cli.radio" in loaded
    assert not [name for name in loaded if name.startswith(("sim", "pymunk", "google.protobuf", "numpy"))]
    groups_loaded = [name for name in loaded if name.startswith("robostack.cli.") and "._" not in name]
    assert groups_loaded == ["robostack.cli.radio"]


@pytest.fixture
def plugins(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    """Three extra registrations: a module that is missing, one that fails on import, one registered twice."""
    (tmp_path / "robostack_test_broken.py").write_text(
        'SUMMARY = "a group whose import fails"\nraise RuntimeError("boom")\n'
    )
    (tmp_path / "robostack_test_good.py").write_text(
        'SUMMARY: str = "a plugin group"\n\ndef main(argv, prog):\n    print(prog, *argv)\n    return 0\n'
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    extra = [
        EntryPoint("missing", "robostack_test_nowhere", ENTRY_POINT_GROUP),
        EntryPoint("broken", "robostack_test_broken", ENTRY_POINT_GROUP),
        EntryPoint("good", "robostack_test_good", ENTRY_POINT_GROUP),
        EntryPoint("good", "robostack_test_broken", ENTRY_POINT_GROUP),  # a second registration: ignored
    ]
    real = list(groups().values())
    monkeypatch.setattr("robostack.cli.entry_points", lambda group: [*real, *extra])
    return tmp_path


def test_a_plugin_group_is_listed_and_run(plugins: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^  good +a plugin group$", out, re.MULTILINE)
    assert re.search(
        r"^  broken +a group whose import fails$", out, re.MULTILINE
    )  # from the source, never run
    assert (
        re.search(r"^  missing +\(cannot be found", out, re.MULTILINE)
        and out.count("\n") == len(groups()) + 3
    )
    assert "robostack_test_broken" not in sys.modules
    assert main(["good", "--flag"]) == 0
    assert capsys.readouterr().out == "robostack good --flag\n"


@pytest.mark.parametrize(("group", "reason"), [("missing", "ModuleNotFoundError"), ("broken", "boom")])
def test_a_broken_plugin_is_one_line(
    plugins: Path, group: str, reason: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([group]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and reason in err and f"the {group} group" in err
    assert "Traceback" not in err


def test_a_reader_that_went_away_is_no_error() -> None:
    """``robostack --help | head -1``: the pipe is closed before the listing is written."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run(
            [sys.executable, "-m", "robostack.cli", "--help"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=60,
            cwd=ROOT,
            check=False,
        )
    finally:
        os.close(write_end)
    assert done.returncode == 0 and done.stderr == ""
