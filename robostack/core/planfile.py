"""Reading plans, orderings and p̂ tables from TOML files, with errors that name file, key and expectation.

Formats (all names are EA names)::

    # plans file                             # ordering file           # p̂ file
    mission = "goal_scored"                  order = ["wander", ...]   wander = 0.95
    [plans]                                  # lowest priority first   shoot = 0.5
    A = ["wander", "acquire", "shoot"]
    [implies]                  # optional: extra ψ_a ⇒ φ_b
    defense = ["acquire"]
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from robostack.core.action import check_probability
from robostack.core.errors import ConfigError
from robostack.core.plans import PlanSet

MAX_TOML_BYTES = 4 * 2**20
"""The largest configuration file read: far beyond any real one (the team file is 6 kB)."""


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; a missing, unreadable, malformed or absurd file is a ``ConfigError`` naming it.

    tomllib's own message names the line and column of a syntax error. At most ``MAX_TOML_BYTES`` are read:
    ``/dev/zero`` or a log file named by mistake must not fill the memory.
    """
    source = str(path)
    try:
        with open(path, "rb") as stream:
            data = stream.read(MAX_TOML_BYTES + 1)
        if len(data) > MAX_TOML_BYTES:
            raise ConfigError(source, "", f"a TOML file of at most {MAX_TOML_BYTES // 2**20} MiB")
        return tomllib.loads(data.decode("utf-8"))
    except ConfigError:  # a ValueError too: it names the problem already
        raise
    except FileNotFoundError:
        raise ConfigError(source, "", "an existing TOML file (no such file)") from None
    except OSError as error:
        raise ConfigError(source, "", f"a readable TOML file ({error.strerror})") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(source, "", f"valid TOML ({error})") from None
    except UnicodeDecodeError:
        raise ConfigError(source, "", "a UTF-8 TOML file") from None
    except ValueError as error:  # tomllib's int() refuses integers of more than 4300 digits
        raise ConfigError(source, "", f"a TOML file of sane numbers ({str(error).split(';')[0]})") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise ConfigError(source, "", "a TOML file nested less deeply") from None


def load_plans(path: str | Path) -> PlanSet:
    source = str(path)
    data = read_toml(path)
    _only_keys(data, {"mission", "plans", "implies"}, source, "")
    mission = _name(data.get("mission"), source, "mission")
    plans_table = data.get("plans")
    if not isinstance(plans_table, dict) or not plans_table:
        raise ConfigError(source, "plans", "a table of plan name = [EA names]", plans_table)
    plans = {name: _names(steps, source, f"plans.{name}") for name, steps in plans_table.items()}
    for name, steps in plans.items():
        if mission in steps:
            raise ConfigError(source, f"plans.{name}", f"EA names, not the mission {mission!r}")
    implies_table = data.get("implies", {})
    if not isinstance(implies_table, dict):
        raise ConfigError(source, "implies", "a table of EA name = [EA names]", implies_table)
    implies = {
        name: _names(targets, source, f"implies.{name}", unique=False)
        for name, targets in implies_table.items()
    }
    return PlanSet(mission=mission, plans=plans, implies=implies)


def load_ordering(path: str | Path) -> tuple[str, ...]:
    """The file's ``order``; a ``[phases]`` table beside it (:func:`load_phase_orderings`) is allowed."""
    return load_phase_orderings(path)[0]


def load_phase_orderings(path: str | Path) -> tuple[tuple[str, ...], dict[str, tuple[str, ...]]]:
    """The file's ``order`` and its optional ``[phases]`` table: more orderings by name (e.g. one per game phase).

    Theorem 1 is checked on ``order`` (``robostack plan check``); what the names of ``[phases]`` mean is up to the
    caller, which refuses names it does not know.
    """
    source = str(path)
    data = read_toml(path)
    _only_keys(data, {"order", "phases"}, source, "")
    if "order" not in data:
        raise ConfigError(source, "order", "a list of EA names, lowest priority first")
    order = _names(data["order"], source, "order")
    table = data.get("phases", {})
    if not isinstance(table, dict):
        raise ConfigError(source, "phases", "a table of name = [EA names]", table)
    phases = {name: _names(steps, source, f"phases.{name}") for name, steps in table.items()}
    return order, phases


def load_p_hat(path: str | Path, actions: frozenset[str] | None = None) -> dict[str, float]:
    """Read ``name = p̂`` lines; with ``actions``, demand exactly those names."""
    source = str(path)
    data = read_toml(path)
    table: dict[str, float] = {}
    for name, value in data.items():
        try:
            table[name] = check_probability(value, name)
        except ValueError:
            raise ConfigError(source, name, "a probability p̂ in (0, 1]", value) from None
    if actions is not None:
        unknown = sorted(set(table) - actions)
        if unknown:
            raise ConfigError(
                source, unknown[0], f"only EAs the plans mention ({', '.join(sorted(actions))})"
            )
        missing = sorted(actions - set(table))
        if missing:
            raise ConfigError(source, missing[0], "a p̂ for every EA the plans mention (this one has none)")
    return table


def _only_keys(data: Mapping[str, Any], allowed: set[str], source: str, where: str) -> None:
    for key in data:
        if key not in allowed:
            path = f"{where}.{key}" if where else key
            raise ConfigError(source, path, f"only the keys {', '.join(sorted(allowed))} (unknown key)")


def _name(value: object, source: str, key: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(source, key, "a non-empty name (string)", value)
    return value


def _names(value: object, source: str, key: str, *, unique: bool = True) -> tuple[str, ...]:
    if not isinstance(value, list) or not value:
        raise ConfigError(source, key, "a non-empty list of EA names", value)
    names = tuple(_name(item, source, f"{key}[{index}]") for index, item in enumerate(value))
    if unique:
        seen: set[str] = set()
        for index, name in enumerate(names):
            if name in seen:
                raise ConfigError(source, f"{key}[{index}]", "each EA once (duplicate name)", name)
            seen.add(name)
    return names
