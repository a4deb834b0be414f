"""The layers show in the imports: wire schemas only in adapters, nothing in the core (shared/DESIGN.md §3)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "robostack"
WIRE = ("robostack.proto", "google.protobuf")
ADAPTERS = ("vision", "referee", "ssllog", "proto", "net", "recording", "radio")


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


MODULES = sorted(path for path in ROOT.rglob("*.py") if not path.name.endswith("_pb2.py"))


@pytest.mark.parametrize("path", MODULES, ids=lambda path: str(path.relative_to(ROOT)))
def test_wire_schemas_are_imported_only_by_adapters(path: Path) -> None:
    area = path.relative_to(ROOT).parts[0]
    wire = {name for name in _imports(path) if name.startswith(WIRE)}
    if area not in ADAPTERS:
        assert not wire, f"{path.relative_to(ROOT)} imports wire formats {sorted(wire)}"


def test_the_core_imports_nothing_else_of_the_project() -> None:
    for path in (ROOT / "core").rglob("*.py"):
        names = _imports(path)
        others = {
            name for name in names if name.startswith("robostack") and not name.startswith("robostack.core")
        }
        assert not others, f"{path.relative_to(ROOT)} imports {sorted(others)}"


@pytest.mark.parametrize("path", MODULES, ids=lambda path: str(path.relative_to(ROOT)))
def test_robostack_never_imports_the_simulator(path: Path) -> None:
    sim = {name for name in _imports(path) if name == "sim" or name.startswith("sim.")}
    assert not sim, f"{path.relative_to(ROOT)} imports {sorted(sim)}"


SIM_MODULE = re.compile(r"\bsim\.[A-Za-z_]")  # sim.cli, sim.runner: not "the sim." ending a sentence


@pytest.mark.parametrize("path", MODULES, ids=lambda path: str(path.relative_to(ROOT)))
def test_robostack_does_not_even_name_the_simulator(path: Path) -> None:
    # `robostack sim` is the sim package's own entry point (pyproject.toml); no table, string or
    # comment under robostack/ names a sim module or the group, so the stack ships without the simulator.
    source = path.read_text()
    named = SIM_MODULE.findall(source)
    literals = [
        node.value
        for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.strip() == "sim"
    ]
    assert not named and not literals, f"{path.relative_to(ROOT)} names the simulator: {named + literals}"


def test_the_decision_layers_see_no_wire_types() -> None:
    for area in ("core", "soccer"):
        for path in (ROOT / area).rglob("*.py"):
            wire = {name for name in _imports(path) if name.startswith(("firmware_proto", *WIRE))}
            assert not wire, f"{path.relative_to(ROOT)} imports {sorted(wire)}"


def test_the_config_mechanism_sits_with_the_error_root() -> None:
    # Every layer declares its configuration with robostack.config, the decision layers included.
    names = _imports(ROOT / "config.py")
    project = {name for name in names if name.startswith("robostack")}
    assert project <= {"robostack.core.errors"}, f"config.py imports {sorted(project)}"
