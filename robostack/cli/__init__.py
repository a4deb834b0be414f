"""``robostack GROUP ...``: the command line; its groups are plugins found through entry points.

A command group registers itself in the ``robostack.commands`` entry-point group (``pyproject.toml``,
``name = "package.module"``), the way python-can finds its interfaces under ``can.interface``: the stack's own
groups live in ``robostack/cli/<group>.py``, and a package that is not part of the stack (the simulator, a
team's tools) adds a group by registering its module, with nothing here naming it. A group module exposes

- ``SUMMARY``, its one-line help, as a plain string literal: the usage listing reads it from the module's
  source (``ast``) without running the module or its package ``__init__``, so ``robostack --help`` imports no
  group and none of numpy, protobuf or pymunk;
- ``main(argv, prog) -> int``, imported only when that group is run (``robostack radio ...`` pays for no other
  group's imports).

User mistakes (``ConfigError``) become one line on stderr and exit code 2; a group that is registered but
cannot be loaded (a missing dependency, a broken plugin) is one line and exit code 1; anything else is a bug
and keeps its traceback.

This is the only place that may read the environment or the wall clock on behalf of the pipeline, and pass
them in (shared/DESIGN.md §4).
"""

from __future__ import annotations

import ast
import importlib.util
import os
import sys
from collections.abc import Sequence
from importlib.abc import InspectLoader
from importlib.machinery import ModuleSpec, PathFinder
from importlib.metadata import EntryPoint, entry_points

from robostack import __version__
from robostack.errors import ConfigError

ENTRY_POINT_GROUP = "robostack.commands"
EXIT_BROKEN = 1
EXIT_USAGE = 2


def groups() -> dict[str, EntryPoint]:
    """Every registered command group by name, sorted; the first registration of a name wins."""
    found: dict[str, EntryPoint] = {}
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(entry.name, entry)
    return dict(sorted(found.items()))


def _find_spec(module: str) -> ModuleSpec | None:
    """The module's spec without importing it or its parent packages (``find_spec`` would run their
    ``__init__``: ``sim``'s imports pymunk)."""
    parts = module.split(".")
    spec = sys.modules[module].__spec__ if module in sys.modules else importlib.util.find_spec(parts[0])
    for depth in range(2, len(parts) + 1):
        if spec is None or spec.name == module or spec.submodule_search_locations is None:
            break
        spec = PathFinder.find_spec(".".join(parts[:depth]), list(spec.submodule_search_locations))
    return spec if spec is not None and spec.name == module else None


def summary(entry: EntryPoint) -> str:
    """The group's ``SUMMARY``, read from its module's source; a one-line reason when it cannot be."""
    try:
        spec = _find_spec(entry.module)
        if spec is None:
            return f"(cannot be found: no module {entry.module})"
        source = spec.loader.get_source(entry.module) if isinstance(spec.loader, InspectLoader) else None
    except (ImportError, OSError, ValueError) as error:
        return f"(cannot be found: {error})"
    if source is None:
        return f"(no source to read the summary from: {entry.module})"
    try:
        tree = ast.parse(source)
    except SyntaxError as error:
        return f"(cannot be loaded: {error})"
    return _literal(tree, "SUMMARY") or ""


def _literal(tree: ast.Module, name: str) -> str | None:
    """The string a module-level ``name = "..."`` (or ``name: str = "..."``) assigns, if there is one."""
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target, value = node.targets[0], node.value
        elif isinstance(node, ast.AnnAssign) and node.value is not None:
            target, value = node.target, node.value
        else:
            continue
        if isinstance(target, ast.Name) and target.id == name and isinstance(value, ast.Constant):
            return value.value if isinstance(value.value, str) else None
    return None


def _usage(found: dict[str, EntryPoint]) -> str:
    lines = [
        "usage: robostack GROUP [ARGS...]   (robostack GROUP --help for a group's commands)",
        "",
        "groups:",
    ]
    width = max((len(name) for name in found), default=0)
    lines += [f"  {name:<{width}}  {summary(entry)}".rstrip() for name, entry in found.items()]
    if not found:
        lines.append(f"  none registered ({ENTRY_POINT_GROUP}): install the package, e.g. make venv")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] == "--version":
        print(f"robostack {__version__}")
        return 0
    found = groups()
    if not args:  # like a group without its command: the usage, as an error
        print(_usage(found), file=sys.stderr)
        return EXIT_USAGE
    if args[0] in ("-h", "--help"):
        try:
            print(_usage(found), flush=True)
        except BrokenPipeError:
            return _reader_gone()
        return 0
    group = args[0]
    if group not in found:
        expected = ", ".join(found) or f"none: no package registers {ENTRY_POINT_GROUP} (make venv)"
        print(f"robostack: unknown group {group!r}; expected one of {expected}", file=sys.stderr)
        return EXIT_USAGE
    return _run_group(group, found[group], args[1:])


def _run_group(group: str, entry: EntryPoint, argv: list[str]) -> int:
    try:
        module = entry.load()
        run = module.main
    except Exception as error:  # a plugin's failure is its own; say which and how to see the traceback
        print(
            f"robostack: the {group} group ({entry.value}) cannot be loaded: {type(error).__name__}: {error} "
            f"(python -c 'import {entry.module}' shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_BROKEN
    try:
        code: int = run(argv, prog=f"robostack {group}")
    except ConfigError as error:
        print(f"robostack {group}: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return _reader_gone()
    return code


def _reader_gone() -> int:
    """The reader went away (``robostack ... | head``): nothing left to say, and nothing to flush at exit
    (the interpreter would otherwise report the broken pipe again when it flushes stdout)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # stdout is no file (captured in a test)
        pass
    return 0
