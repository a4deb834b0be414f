"""Record codecs compiled from the field table at import: one straight-line function per layout and direction.

``fields.Layout`` is the one table of the wire format. Interpreting it field by field (``Layout.pack`` and
``Layout.unpack``) costs a loop iteration, a tuple unpack and a call per field, on the hot path of every control
tick: an 11-robot frame is 99 fields each way. :func:`compile_packer` and :func:`compile_unpacker` write the
same work out as Python source, with every offset, mask, sign bit, scale and range as a literal, and ``exec``
it once at import (as ``dataclasses`` and ``collections.namedtuple`` build their methods). Nothing here is a
second description of the layout: change a row of ``fields`` and the functions change with it.

Both functions cover only the common case and return ``None`` otherwise: the packer when a value is not of its
field's usual type (a float for a scaled field, ``True``/``False`` for a flag, an ``int`` for an integer) or
out of range, the unpacker when a reserved bit is set or a code is out of range. The caller then runs the
general path (``Field.quantise``, ``Layout.unpack``), which encodes the unusual-but-legal values and raises the
error naming the field for the rest. The bytes are the same either way; ``tests/firmware_proto`` compares the
two paths on arbitrary input.

Field kinds, from the table: a field with ``per_unit`` other than 1 is a scaled number (``round(value *
per_unit)``, halves away from zero, as ``fields.round_half_away``); a one-bit field whose unit is ``bool`` is a
flag; any other field is an integer, optionally mapped to an enum member by ``enums``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

from firmware_proto.fields import Field, Layout

Packer = Callable[[Any], int | None]
"""A record (anything with one attribute per field name) → its wire word, or ``None``: use the general path."""
ValuePacker = Callable[..., int | None]
"""The same from the field values as arguments (:func:`compile_value_packer`)."""
Unpacker = Callable[[int], tuple[Any, ...] | None]
"""A wire word → the record's values in the caller's order, or ``None``: use the general path."""


def kind(field: Field) -> str:
    """``number``, ``flag`` or ``integer`` (see the module docstring)."""
    if field.per_unit != 1:
        return "number"
    if field.width == 1 and field.unit == "bool":
        return "flag"
    return "integer"


def _check_fits(layout: Layout) -> None:
    """The generated code masks only signed codes: every declared code range must fit its width."""
    for f in layout.fields:
        low, high = (-(1 << (f.width - 1)), (1 << (f.width - 1)) - 1) if f.signed else (0, (1 << f.width) - 1)
        if not low <= f.code_min <= f.code_max <= high:
            raise ValueError(
                f"{layout.name}.{f.name}: codes {f.code_min}..{f.code_max} do not fit {f.width} bits"
            )


def _compile(name: str, lines: list[str], namespace: dict[str, object]) -> Any:
    source = "\n".join(lines) + "\n"
    exec(compile(source, f"<firmware_proto.codegen {name}>", "exec"), namespace)  # noqa: S102 (source from the table)
    function = namespace[name]
    function.__source__ = source  # type: ignore[attr-defined]  # for a reader who wants to see what runs
    return function


def compile_packer(layout: Layout) -> Packer:
    """``pack(record)``: the record's unsigned little-endian word (``to_bytes(layout.size, "little")`` gives
    the wire bytes), or ``None`` when a value needs the general path."""
    prologue = [
        f"def pack_{layout.name}(record):",
        *[f"    {f.name} = record.{f.name}" for f in layout.fields],
    ]
    return _compile(f"pack_{layout.name}", prologue + _packer_body(layout), {})  # type: ignore[no-any-return]


def compile_value_packer(layout: Layout, args: Sequence[str], *, trusted: bool = False) -> ValuePacker:
    """``pack(*values)``, the values of the fields named in ``args`` (every field once, in the caller's order):
    the word :func:`compile_packer`'s function gives for a record of those values, for a caller that has the
    values at hand and need not build a record to pack it.

    ``trusted``: the caller has checked every value already (each of its field's usual type — a float for a
    scaled field, a bool for a flag, an int for an integer — and in range), so the function only quantises and
    shifts, and never returns ``None``; given anything else its word is wrong, so only a caller that made the
    values itself (``robostack.radio.wire``'s converter, which clamps them) may use it.
    """
    if sorted(args) != sorted(f.name for f in layout.fields):
        raise ValueError(f"{layout.name}: args {list(args)} must name every field once")
    name = f"pack_{layout.name}_{'trusted' if trusted else 'values'}"
    prologue = [f"def {name}({', '.join(args)}):"]
    return _compile(name, prologue + _packer_body(layout, checked=not trusted), {})  # type: ignore[no-any-return]


def _packer_body(layout: Layout, checked: bool = True) -> list[str]:
    """The packer's checks (unless not ``checked``), quantisation and word, from locals named after the fields."""
    _check_fits(layout)
    lines: list[str] = []
    checks: list[str] = []
    quantise: list[str] = []
    terms: list[str] = []
    for f in layout.fields:
        n, k = f.name, kind(f)
        if k == "number":
            checks.append(f"{n}.__class__ is float and {f.minimum!r} <= {n} <= {f.maximum!r}")
            # round half away from zero, exactly: the fractional part of a double is exact
            quantise += [
                f"    s = {n} * {f.per_unit!r}",
                f"    {n} = int(s)",
                f"    if s - {n} >= 0.5:",
                f"        {n} += 1",
            ]
            if f.minimum < 0:
                quantise += [f"    elif s - {n} <= -0.5:", f"        {n} -= 1"]
        elif k == "flag":
            checks.append(f"({n} is True or {n} is False)")
        else:
            checks.append(
                f"{n}.__class__ is not bool and isinstance({n}, int) and {f.code_min} <= {n} <= {f.code_max}"
            )
        code = f"({n} & {(1 << f.width) - 1:#x})" if f.signed else n
        terms.append(f"{code} << {f.offset}" if f.offset else code)
    if checked:
        lines += [
            "    if not (",
            *[f"        {c}{' and' if i < len(checks) - 1 else ''}" for i, c in enumerate(checks)],
            "    ):",
            "        return None",
        ]
    lines += [*quantise, f"    return {' | '.join(terms)}"]
    return lines


def _value(field: Field, enum: bool) -> str:
    """The expression of a field's value from its code (a local named after the field)."""
    n, k = field.name, kind(field)
    if k == "number":
        return f"{n} / {field.per_unit!r}"
    if k == "flag":
        return f"{n} == 1"
    return f"enum_{n}[{n}]" if enum else n


def compile_unpacker(
    layout: Layout, order: Sequence[str], enums: Mapping[str, Sequence[object]] | None = None
) -> Unpacker:
    """``unpack(word)``: the values of the fields named in ``order`` (SI for scaled fields, ``bool`` for flags,
    ``enums[name][code]`` for an integer field given there), or ``None`` when a reserved bit is set or a code is
    out of range. ``word`` is the record's bytes read as an unsigned little-endian integer."""
    _check_fits(layout)
    enums = dict(enums or {})
    by_name = layout.by_name()
    if sorted(order) != sorted(by_name) or not set(enums) <= set(by_name):
        raise ValueError(f"{layout.name}: order {list(order)} must name every field once")
    lines = [f"def unpack_{layout.name}(word):"]
    if layout.reserved_mask:
        lines += [f"    if word & {layout.reserved_mask:#x}:", "        return None"]
    checks: list[str] = []
    for f in layout.fields:
        mask, n = (1 << f.width) - 1, f.name
        bits = f"word >> {f.offset}" if f.offset else "word"
        if f.offset + f.width < 8 * layout.size:
            bits = f"({bits}) & {mask:#x}"
        if f.signed:
            sign = 1 << (f.width - 1)
            lines.append(f"    {n} = (({bits}) ^ {sign:#x}) - {sign:#x}")
            low, high = -sign, sign - 1
        else:
            lines.append(f"    {n} = {bits}")
            low, high = 0, mask
        if f.code_min > low:
            checks.append(f"{f.code_min} <= {n}")
        if f.code_max < high:
            checks.append(f"{n} <= {f.code_max}")
    if checks:
        lines += [f"    if not ({' and '.join(checks)}):", "        return None"]
    values = [_value(by_name[n], n in enums) for n in order]
    lines.append(f"    return ({', '.join(values)},)")
    namespace: dict[str, object] = {f"enum_{n}": tuple(members) for n, members in enums.items()}
    return _compile(f"unpack_{layout.name}", lines, namespace)  # type: ignore[no-any-return]


T = TypeVar("T")


def fast_init(cls: type[T]) -> type[T]:
    """Give the frozen dataclass ``cls`` an ``__init__`` that fills the instance's ``__dict__`` directly.

    A frozen dataclass's own ``__init__`` calls ``object.__setattr__`` once per field (≈ 1 µs for a
    nine-field record, more than packing it); this one has the same signature and defaults and stores the
    same attributes, as ``pickle`` restores an instance. Instances stay frozen (``__setattr__`` still
    raises), compare and hash alike. Only for a plain record: no ``__post_init__``, no ``__slots__``, no
    default factories (checked here).
    """
    if not dataclasses.is_dataclass(cls) or not cls.__dataclass_params__.frozen:  # type: ignore[attr-defined]
        raise TypeError(f"{cls.__name__}: fast_init is for frozen dataclasses")
    if hasattr(cls, "__post_init__") or "__slots__" in vars(cls):
        raise TypeError(f"{cls.__name__}: fast_init skips __post_init__ and needs an instance __dict__")
    params, stores, defaults = [], [], {}
    for f in dataclasses.fields(cls):
        if not f.init or f.default_factory is not dataclasses.MISSING:
            raise TypeError(f"{cls.__name__}.{f.name}: fast_init needs plain fields")
        if f.default is dataclasses.MISSING:
            params.append(f.name)
        else:
            defaults[f"default_{f.name}"] = f.default
            params.append(f"{f.name}=default_{f.name}")
        stores.append(f"    d[{f.name!r}] = {f.name}")
    lines = [f"def __init__(self, {', '.join(params)}):", "    d = self.__dict__", *stores]
    init = _compile("__init__", lines, defaults)
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    cls.__init__ = init  # type: ignore[method-assign]
    return cls
