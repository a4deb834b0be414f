"""One configuration mechanism: a TOML table into a frozen dataclass, checked the same way in code and in files.

A configuration is a frozen dataclass whose annotations are the types and whose ranges are field metadata::

    @dataclass(frozen=True, slots=True)
    class SafetyConfig:
        speed_margin: float = setting(0.1, minimum=0.0, below=1.0)

        def __post_init__(self) -> None:
            check(self)  # the same checks whether the config was built in code or loaded from a file

:func:`load` turns a table (``tomllib``'s dict) into such a dataclass: floats (integers accepted), integers, strict
booleans, strings, enums (by name or value, any case), nested dataclasses (a sub-table merged onto the default),
tuples (arrays), and ``X | None``. An unknown key, a wrong type, a non-finite number or a value out of range is a
:class:`~robostack.errors.ConfigError` naming the file and the dotted key (``tracker.robot_noise.position_sigma``),
what was expected and what was got, in one line. Rules that tie several fields together stay in the dataclass's
``__post_init__``; their errors are re-labelled with the file and the table they came from.

:func:`to_table` is the inverse (enums as their text, tuples as lists), and :func:`to_toml` writes such a table.

This module imports nothing of robostack but the error root, so every layer may use it.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import re
import types
import typing
from collections.abc import Mapping
from typing import Any, TypeVar

from robostack.core.errors import ConfigError

T = TypeVar("T")
_LIMITS = "robostack.config"  # the field-metadata key
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]{1,64}")
_MISSING: Any = dataclasses.MISSING


@dataclasses.dataclass(frozen=True, slots=True)
class Limits:
    """What a field accepts beyond its type: bounds (inclusive ``minimum``/``maximum``, exclusive
    ``above``/``below``) for numbers, ``choices`` for anything. On a tuple they apply to every item."""

    minimum: float | None = None
    maximum: float | None = None
    above: float | None = None
    below: float | None = None
    choices: tuple[object, ...] | None = None

    def allows(self, value: Any) -> bool:
        if self.choices is not None and value not in self.choices:
            return False
        return not (
            (self.minimum is not None and value < self.minimum)
            or (self.maximum is not None and value > self.maximum)
            or (self.above is not None and value <= self.above)
            or (self.below is not None and value >= self.below)
        )

    def describe(self, noun: str) -> str:
        """``noun`` with its bounds: "a finite number > 0", "an integer in [0, 15]"."""
        low = (self.minimum, "[", ">=") if self.minimum is not None else (self.above, "(", ">")
        high = (self.maximum, "]", "<=") if self.maximum is not None else (self.below, ")", "<")
        if low[0] is not None and high[0] is not None:
            return f"{noun} in {low[1]}{_number(low[0])}, {_number(high[0])}{high[1]}"
        if low[0] is not None:
            return f"{noun} {low[2]} {_number(low[0])}"
        if high[0] is not None:
            return f"{noun} {high[2]} {_number(high[0])}"
        return noun


def setting(
    default: Any = _MISSING,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    above: float | None = None,
    below: float | None = None,
    choices: tuple[object, ...] | None = None,
) -> Any:
    """A dataclass field with a default (none: required) and the :class:`Limits` :func:`check` applies."""
    if (minimum is not None and above is not None) or (maximum is not None and below is not None):
        raise TypeError("setting(): give at most one lower and one upper bound")
    limits = Limits(minimum, maximum, above, below, choices)
    return dataclasses.field(default=default, metadata={_LIMITS: limits})


def limits_of(field: dataclasses.Field[Any]) -> Limits:
    """The limits :func:`setting` gave a field (none: only its type is checked)."""
    limits: Limits = field.metadata.get(_LIMITS, Limits())
    return limits


def check(instance: object) -> None:
    """Raise a ``ConfigError`` (source: the class name) unless every field has its type and is in its limits.

    Nested dataclasses are only checked to be of their class: they checked themselves when they were built.
    """
    place = _Place(type(instance).__name__, (), loading=False)
    for name, kind, limits, _ in _fields(type(instance)):
        _value(kind, getattr(instance, name), limits, place.at(name))


def load(cls: type[T], table: Mapping[str, Any], source: str = "config", *, prefix: str = "") -> T:
    """Build ``cls`` from a parsed TOML table; keys left out keep their defaults.

    ``source`` (a file name) and ``prefix`` (the table's dotted key in that file) name the place of a mistake.
    """
    path = tuple(prefix.split(".")) if prefix else ()
    return _build(cls, table, _Place(source, path, loading=True))


def to_table(instance: Any) -> dict[str, Any]:
    """The configuration as a plain table (``None`` kept), which :func:`load` turns back into an equal one."""
    return {field.name: _plain(getattr(instance, field.name)) for field in dataclasses.fields(instance)}


def to_toml(table: Mapping[str, Any]) -> str:
    """A table from :func:`to_table` as a TOML document; ``None`` (not set) is left out, as TOML has no null."""
    lines: list[str] = []
    _write_table(table, (), lines)
    return "\n".join(lines).strip() + "\n"


# --- the types ---------------------------------------------------------------------------------------------


_Fields = tuple[tuple[str, Any, Limits, dataclasses.Field[Any]], ...]
_FIELDS: dict[type, _Fields] = {}  # a cache: type hints are resolved once per class


def _fields(cls: type) -> _Fields:
    """(name, type, limits, field) of every field ``__init__`` takes; the annotations are strings
    (``from __future__ import annotations``), resolved in the class's module."""
    if cls not in _FIELDS:
        hints = typing.get_type_hints(cls)
        _FIELDS[cls] = tuple(
            (field.name, hints[field.name], limits_of(field), field)
            for field in dataclasses.fields(cls)
            if field.init
        )
    return _FIELDS[cls]


@dataclasses.dataclass(frozen=True, slots=True)
class _Place:
    """Where a value is: the source (file or class name) and its key path; ``loading`` from a table (convert
    from TOML shapes) or checking a value built in code (no conversion)."""

    source: str
    path: tuple[str | int, ...]
    loading: bool

    def at(self, part: str | int) -> _Place:
        return _Place(self.source, (*self.path, part), self.loading)

    def fail(self, expected: str, got: object) -> typing.NoReturn:
        raise ConfigError(self.source, _dotted(self.path), expected, _shown(got))


def _value(kind: Any, value: Any, limits: Limits, place: _Place, base: object = None) -> Any:
    """``value`` checked against ``kind`` and ``limits``; when loading, converted from its TOML shape (a
    sub-table merged onto ``base``)."""
    loading = place.loading
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        inner = [arg for arg in typing.get_args(kind) if arg is not type(None)]
        if len(inner) != 1:
            raise TypeError(f"{kind}: only X | None unions are configuration types")
        return None if value is None else _value(inner[0], value, limits, place, base)
    if origin is tuple:
        return _tuple(kind, value, limits, place)
    if kind is float:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and _finite(value)
        result = float(value) if ok and loading else value
    elif kind is int or kind is bool or kind is str:
        ok = isinstance(value, kind) and (kind is bool or not isinstance(value, bool))
        result = value
    elif isinstance(kind, type) and issubclass(kind, enum.Enum):
        result = _member(kind, value) if loading else value
        ok = isinstance(result, kind)
    elif isinstance(kind, type) and dataclasses.is_dataclass(kind):
        if loading and isinstance(value, Mapping):
            return _build(kind, value, place, base)
        return value if isinstance(value, kind) else place.fail(_describe(kind, limits, loading), value)
    else:
        raise TypeError(f"{kind}: not a configuration type")
    if not (ok and limits.allows(result)):
        place.fail(_describe(kind, limits, loading), value)
    return result


def _tuple(kind: Any, value: Any, limits: Limits, place: _Place) -> Any:
    loading = place.loading
    args = typing.get_args(kind)
    variadic = len(args) == 2 and args[1] is Ellipsis
    if not isinstance(value, (list, tuple) if loading else tuple):
        place.fail(_describe(kind, limits, loading), value)
    if not variadic and len(value) != len(args):
        place.fail(f"an array of {len(args)} items", value)
    items = tuple(
        _value(args[0] if variadic else args[index], item, limits, place.at(index))
        for index, item in enumerate(value)
    )
    return items if loading else value


def _build(cls: type[T], table: Any, place: _Place, base: object = None) -> T:
    """``cls`` from a table; keys left out come from ``base`` (the field's default) or the class defaults."""
    if not isinstance(table, Mapping):
        place.fail("a table", table)
    fields = _fields(cls)
    names = {name for name, *_ in fields}
    for key in table:
        if key not in names:
            place.at(str(key)).fail(f"a known key (one of {', '.join(sorted(names))})", None)
    values: dict[str, Any] = {}
    for name, kind, limits, field in fields:
        default = _default(field) if base is None else getattr(base, name)
        if name in table:
            nested = None if default is _MISSING else default
            values[name] = _value(kind, table[name], limits, place.at(name), nested)
        elif default is not _MISSING:
            values[name] = default
        else:
            place.at(name).fail(f"{_describe(kind, limits, True)} (required)", None)
    try:
        return cls(**values)
    except ConfigError as error:  # a rule across fields, from __post_init__: name it in the file
        key = ".".join(part for part in (_dotted(place.path), error.key) if part)
        raise ConfigError(place.source, key, error.expected, _shown(error.got)) from None


def _default(field: dataclasses.Field[Any]) -> Any:
    if field.default is not _MISSING:
        return field.default
    factory = field.default_factory
    return factory() if callable(factory) else _MISSING


def _member(kind: type[enum.Enum], value: object) -> object:
    """The member ``value`` names (its name or value, any case), else ``value`` itself (then refused)."""
    for member in kind:
        if isinstance(value, str) and value.lower() in (member.name.lower(), str(member.value).lower()):
            return member
        if isinstance(value, int) and not isinstance(value, bool) and member.value == value:
            return member
    return value


def _describe(kind: Any, limits: Limits, loading: bool) -> str:
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        return _describe(next(arg for arg in typing.get_args(kind) if arg is not type(None)), limits, loading)
    if origin is tuple:
        args = typing.get_args(kind)
        return f"an array ({_describe(args[0], limits, loading)} each)"
    if isinstance(kind, type) and issubclass(kind, enum.Enum):
        members = limits.choices if limits.choices is not None else tuple(kind)
        return "one of " + ", ".join(json.dumps(_plain(member)) for member in members)
    if limits.choices is not None:
        return "one of " + ", ".join(json.dumps(_plain(choice)) for choice in limits.choices)
    nouns = {float: "a finite number", int: "an integer", bool: "true or false", str: "a string"}
    if kind in nouns:
        return limits.describe(nouns[kind])
    return "a table" if loading else f"an instance of {getattr(kind, '__name__', kind)}"


# --- showing values -----------------------------------------------------------------------------------------


class _Shown:
    """A value as an error message shows it: short, one line, never the whole of a huge or deep input."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


def _shown(value: object) -> object:
    if isinstance(value, enum.Enum):  # before int: an IntEnum member is an int
        return _Shown(json.dumps(_text(value)))
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**18:
        return _Shown(f"an integer of {value.bit_length()} bits")
    if value is None or isinstance(value, bool | int | float):
        return value
    if isinstance(value, str):
        return value if len(value) <= 60 else value[:57] + "..."
    if isinstance(value, Mapping):
        text = "a table"
    elif isinstance(value, list | tuple):
        text = f"an array of {len(value)} items"
    else:
        text = f"a {type(value).__name__}"
    return _Shown(text)


def _dotted(path: tuple[str | int, ...]) -> str:
    """``tracker.robot_noise.position_sigma``, ``rates_hz[1]``; an odd key is quoted as TOML would."""
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            key = part if _BARE_KEY.fullmatch(part) else json.dumps(part[:40])
            text += f".{key}" if text else key
    return text


def _finite(value: int | float) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an integer too large for a float
        return False


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(value)


def _text(member: enum.Enum) -> str:
    """An enum member as files write it: its value if that is a string ("A"), else its name ("blue")."""
    return member.value if isinstance(member.value, str) else member.name.lower()


# --- writing tables -----------------------------------------------------------------------------------------


def _plain(value: Any) -> Any:
    if isinstance(value, enum.Enum):
        return _text(value)
    if isinstance(value, tuple | list):
        return [_plain(item) for item in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return to_table(value)
    return value


def _write_table(table: Mapping[str, Any], path: tuple[str, ...], lines: list[str]) -> None:
    tables = {key: value for key, value in table.items() if isinstance(value, Mapping)}
    for key, value in table.items():
        if value is not None and key not in tables:
            lines.append(f"{_dotted((key,))} = {_toml_value(value)}")
    for key, value in tables.items():
        lines += ["", f"[{_dotted((*path, key))}]"]
        _write_table(value, (*path, key), lines)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value) if _finite(value) else str(value).replace("inf", "+inf").replace("-+", "-")
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(item) for item in value) + "]"
    raise TypeError(f"{type(value).__name__}: not a TOML value")
