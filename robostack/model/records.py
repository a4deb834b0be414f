"""``fast_init``: a cheaper ``__init__`` for the frozen, slotted records built many times a tick.

A frozen dataclass's own ``__init__`` stores each field with ``object.__setattr__(self, name, value)``: a global
look-up, an attribute look-up and a call by name per field, ≈ 1.7 µs for a seven-field detection. The one made
here has the same signature and defaults and stores each field through its slot's descriptor (``__set__`` of
the class's member descriptor, looked up once), ≈ 1.0 µs: the same values in the same slots, so instances
compare, hash, copy, pickle and print alike and stay frozen (``__setattr__`` still raises).

It is the slotted sibling of ``firmware_proto.codegen.fast_init``, which fills an instance ``__dict__``; the
model and the adapters may not import ``firmware_proto`` (the robots' wire format), and a ``__dict__`` would
cost these records their slots (slower attribute reads, and more memory per detection). Only for plain
records: no ``__post_init__``, no default factories, every field in ``__init__`` (checked). A class whose
``__init__`` is not Python code (compiled by mypyc: native already) is left as it is.
"""

from __future__ import annotations

import dataclasses
import types
from typing import Any, TypeVar

T = TypeVar("T")


def fast_init(cls: type[T]) -> type[T]:
    """Give the frozen slotted dataclass ``cls`` an ``__init__`` that fills the slots directly; returns ``cls``."""
    if not isinstance(vars(cls).get("__init__"), types.FunctionType):  # compiled (mypyc): native already
        return cls
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not params.frozen:
        raise TypeError(f"{cls.__name__}: fast_init is for frozen dataclasses")
    if hasattr(cls, "__post_init__") or "__slots__" not in vars(cls):
        raise TypeError(f"{cls.__name__}: fast_init would skip __post_init__, and it needs slots")
    names, defaults, stores = [], {}, []
    namespace: dict[str, Any] = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if not f.init or f.default_factory is not dataclasses.MISSING:
            raise TypeError(f"{cls.__name__}.{f.name}: fast_init needs plain fields")
        if f.default is dataclasses.MISSING:
            names.append(f.name)
        else:
            defaults[f"default_{f.name}"] = f.default
            names.append(f"{f.name}=default_{f.name}")
        namespace[f"set_{f.name}"] = vars(cls)[f.name].__set__
        stores.append(f"    set_{f.name}(self, {f.name})")
    namespace.update(defaults)
    source = "\n".join([f"def __init__(self, {', '.join(names)}):", *stores, ""])
    exec(compile(source, f"<fast_init {cls.__qualname__}>", "exec"), namespace)  # noqa: S102
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    cls.__init__ = init  # type: ignore[method-assign]
    return cls
