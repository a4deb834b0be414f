"""The layers as a test: one allow-list per folder, so that a file's path says what it may import.

The table below *is* the architecture of shared/DESIGN.md §3. Read from the bottom up: the core is the paper
and imports nothing else; the error root and the configuration mechanism (``robostack.config``, which itself
imports only the error root) sit beneath every other layer; the model imports nothing but the error root; the
decision layers (``soccer``, ``safety``) see only the core and the model; adapters turn wire formats into model
types and never see a policy, the pipeline or the CLI; the recorder (``recording``) is an adapter that may
also take the pipeline's tick (it is the pipeline's tap) and read the official log format (``ssllog``, the
adapters' shared part, for ``log convert``), never a policy, safety, another adapter or the CLI;
the composers (``pipeline``, ``team_config``, ``daemon``, ``replay``) may use any part of the stack but the
CLI; the CLI may use everything. Nothing under
``robostack/`` names ``sim``, not even in a string. ``firmware_proto`` is the robots' wire format and imports
nothing of robostack; ``sim`` may use both.

A module may always import its own folder. Only project imports are checked (robostack, firmware_proto, sim,
tools, tests, and ``google.protobuf``, which counts as a wire schema); third-party libraries are not. A new
folder or top-level module fails :func:`test_every_folder_has_a_row` until it gets a row here.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
ROBOSTACK = REPO / "robostack"


@dataclass(frozen=True)
class Rule:
    """What a layer may import: module prefixes allowed, and prefixes refused inside them."""

    allow: tuple[str, ...]
    refuse: tuple[str, ...] = ()

    def permits(self, name: str) -> bool:
        return _under(name, self.allow) and not _under(name, self.refuse)


def _under(name: str, prefixes: tuple[str, ...]) -> bool:
    return any(name == prefix or name.startswith(prefix + ".") for prefix in prefixes)


ERROR_ROOT = ("robostack.errors", "robostack.core.errors")
BASE = (*ERROR_ROOT, "robostack.config")  # the error root and the one configuration mechanism
MODEL = ("robostack.model",)
WIRE = ("robostack.proto", "google.protobuf")  # the SSL wire schemas
SHARED = ("robostack.input_stats", "robostack.resources")  # small helpers that import nothing of the project
ADAPTER = (*BASE, *MODEL, *SHARED)
COMPOSER = Rule(("robostack", "firmware_proto"), refuse=("robostack.cli", *WIRE))

LAYERS: dict[str, Rule] = {
    # The bottom: the paper, the error root (re-exported from the core), the configuration mechanism, our terms.
    "core": Rule(()),
    "errors": Rule(ERROR_ROOT),
    "config": Rule(ERROR_ROOT),
    "model": Rule(ERROR_ROOT),
    # Decisions: the paper and the model only (and how they are configured), no wire type and no adapter.
    "soccer": Rule(("robostack.core", *MODEL, *BASE)),
    "safety": Rule(("robostack.core", *MODEL, *BASE)),
    # Leaves the adapters (and the sim) share.
    "input_stats": Rule(()),
    "resources": Rule(()),
    # Adapters: a wire format in, model types out.
    "proto": Rule(("google.protobuf", *BASE)),
    "net": Rule(ADAPTER),
    "vision": Rule((*ADAPTER, *WIRE, "robostack.net")),
    "referee": Rule((*ADAPTER, *WIRE, "robostack.net")),
    "ssllog": Rule((*ADAPTER, *WIRE)),
    "radio": Rule((*ADAPTER, "firmware_proto")),
    # The recorder: like an adapter it knows wire schemas (the SSL datagrams' descriptors) and the model; like
    # a composer it takes the pipeline's tick (and is the pipeline's tap) — but never a policy, safety or the CLI.
    # It reads the official log format (``ssllog``, the adapters' shared part) to convert competition logs.
    "recording": Rule((*ADAPTER, *WIRE, "robostack.pipeline", "robostack.ssllog")),
    # Composers: any part of the stack but the CLI; the wire schemas stay behind the adapters.
    "pipeline": COMPOSER,
    "daemon": COMPOSER,
    "replay": COMPOSER,
    "team_config": COMPOSER,
    # The command line: everything of the stack (the simulator's group is loaded by name, never imported).
    "cli": Rule(("robostack", "firmware_proto"), refuse=WIRE),
    "__init__": Rule(()),
}

PACKAGES: dict[str, Rule] = {
    "firmware_proto": Rule(()),
    "sim": Rule(("robostack", "firmware_proto", "google.protobuf")),
}

ADAPTERS = ("proto", "net", "vision", "referee", "ssllog", "radio")
WIRE_READERS = (*ADAPTERS, "recording")  # the layers that may see the SSL wire schemas
PROJECT = ("robostack", "firmware_proto", "sim", "tools", "tests", "google.protobuf")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    base = REPO.joinpath(*name.split("."))
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports (``from x import y`` counts as ``x.y`` when ``y`` is a module)."""
    package = _module_name(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package[: len(package) - node.level + 1]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                names.add(f"{base}.{alias.name}" if _is_module(f"{base}.{alias.name}") else base)
    return {name for name in names if _under(name, PROJECT)}


def _layer(path: Path) -> tuple[str, str, Rule]:
    """The row that governs ``path``: (its name in the table, its own package, the rule)."""
    top = path.relative_to(REPO).parts[0]
    if top != "robostack":
        return top, top, PACKAGES[top]
    area = path.relative_to(ROBOSTACK).parts[0].removesuffix(".py")
    own = "robostack" if area == "__init__" else f"robostack.{area}"
    if area not in LAYERS:
        pytest.fail(f"robostack/{area} has no row in tests/test_layers.py: add one to LAYERS")
    return area, own, LAYERS[area]


MODULES = sorted(path for top in ("robostack", *PACKAGES) for path in (REPO / top).rglob("*.py"))


def test_every_folder_has_a_row() -> None:
    areas = {path.name.removesuffix(".py") for path in ROBOSTACK.iterdir() if path.suffix == ".py"}
    areas |= {path.name for path in ROBOSTACK.iterdir() if path.is_dir() and any(path.rglob("*.py"))}
    missing = sorted(areas - LAYERS.keys())
    assert not missing, (
        f"robostack/{', robostack/'.join(missing)} has no row in tests/test_layers.py: add one to LAYERS "
        "saying what it may import (shared/DESIGN.md §3)"
    )


@pytest.mark.parametrize("path", MODULES, ids=lambda path: str(path.relative_to(REPO)))
def test_each_module_imports_only_what_its_layer_allows(path: Path) -> None:
    area, own, rule = _layer(path)
    refused = sorted(name for name in _imports(path) if not (_under(name, (own,)) or rule.permits(name)))
    assert not refused, f"{path.relative_to(REPO)} ({area}) may not import {refused}; see LAYERS/PACKAGES"


def test_the_table_keeps_the_design_rules() -> None:
    """DESIGN.md §3 in the table's own terms, so that loosening a row is a visible decision."""
    decision = ("robostack.core", "robostack.model", *BASE)
    for area in ("soccer", "safety"):
        assert set(LAYERS[area].allow) <= set(decision), area
    assert set(LAYERS["model"].allow) <= set(ERROR_ROOT)
    assert not LAYERS["core"].allow
    for area in ADAPTERS:
        rule = LAYERS[area]
        for other in ("robostack.soccer", "robostack.safety", "robostack.pipeline", "robostack.cli"):
            assert not rule.permits(other), f"{area} may import {other}"
    recording = LAYERS["recording"]
    for other in (
        "robostack.soccer",
        "robostack.safety",
        "robostack.cli",
        "robostack.radio",
        "robostack.vision",
        "robostack.referee",
    ):
        assert not recording.permits(other), f"recording may import {other}"
    for area, rule in LAYERS.items():
        assert not rule.permits("sim"), f"robostack/{area} may import sim"
        if area not in WIRE_READERS:
            assert not rule.permits("robostack.proto") and not rule.permits("google.protobuf"), area
    assert not PACKAGES["firmware_proto"].permits("robostack")
    assert set(LAYERS["config"].allow) <= set(ERROR_ROOT)


SIM_MODULE = re.compile(r"\bsim\.[A-Za-z_]")  # sim.cli, sim.runner: not "the sim." ending a sentence


@pytest.mark.parametrize(
    "path",
    [path for path in MODULES if path.is_relative_to(ROBOSTACK)],
    ids=lambda path: str(path.relative_to(REPO)),
)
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
    assert not named and not literals, f"{path.relative_to(REPO)} names the simulator: {named + literals}"
