"""The SSL wire schemas: ``.proto`` sources and the Python code protoc generated from them (committed).

Only the adapters (``robostack.vision``, ``robostack.referee``, ``robostack.ssllog``, and the sim's simulation
protocol) import this package; the rest of the stack sees dataclasses in SI units. The schemas are written from
the field tables in shared/reference/ssl_protocols.md (proto2, no package except the 2014 legacy files).
Regenerate with ``python -m tools.gen_protos``; a test regenerates into a temporary folder and compares.

Beside the generated code lives what every SSL decoder shares, written once: :func:`parse` (the rejections
all of them make), :func:`unknown_varints`, the wire's units (:mod:`~robostack.proto.units`) and the
legacy-geometry test (:mod:`~robostack.proto.legacy`), and :func:`wire_text` for the strings on the wire.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from google.protobuf import unknown_fields
from google.protobuf.message import DecodeError as ProtobufDecodeError
from google.protobuf.message import Message

from robostack.errors import DecodeError

M = TypeVar("M", bound=Message)
_VARINT = 0  # the protobuf wire type of integers and enums


def missing_fields(message: Message) -> list[str]:
    """The dotted paths of the required fields ``message`` lacks (proto2; empty when it is complete)."""
    # FindInitializationErrors is public protobuf API that the stubs leave out.
    errors: list[str] = message.FindInitializationErrors()  # type: ignore[attr-defined]
    return errors


def parse(
    message: M,
    datagram: bytes,
    error: type[DecodeError],
    before_completeness: Callable[[M], None] | None = None,
    *,
    allow_empty: bool = False,
    check_required: bool = True,
) -> M:
    """Parse one datagram into ``message`` with the rejections every wire adapter shares.

    Raises ``error`` with kind ``empty`` (zero bytes), ``not_protobuf`` (the parser refused it) or
    ``missing_required`` (a proto2 required field is absent). ``before_completeness`` runs in between, for a
    check that must name a cause before the generic "missing" (the Referee's closed enums).

    The SSL simulation protocol (the sim's side of it) reads differently, and says so with the two flags:
    zero bytes are a valid empty command (``allow_empty``), and a missing required field refuses only the
    part it is in, the rest of the datagram still applies (``check_required=False``).
    """
    if not datagram and not allow_empty:
        raise error("empty", "zero-length datagram")
    try:
        message.ParseFromString(datagram)
    except ProtobufDecodeError as problem:
        raise error("not_protobuf", f"{len(datagram)} bytes: {problem}") from problem
    if before_completeness is not None:
        before_completeness(message)
    if check_required and not message.IsInitialized():
        raise error("missing_required", ", ".join(missing_fields(message)))
    return message


def unknown_varints(message: Message) -> list[tuple[int, int]]:
    """(field number, value) of every top-level varint ``message``'s schema did not know, in wire order.

    proto2 enums are closed, so an enum number the schema lacks lands here and leaves its field unset; a
    message of another schema read under this one leaves its integers here.
    """
    unknown = unknown_fields.UnknownFieldSet(message)
    varints: list[tuple[int, int]] = []
    for index in range(len(unknown)):
        item = unknown[index]
        if item.wire_type == _VARINT:
            varints.append((item.field_number, item.data))
    return varints


REPLACEMENT = "\ufffd"
"""What stands for each byte of a wire string that is not valid UTF-8 (U+FFFD, the Unicode replacement)."""


def wire_text(value: str | bytes) -> tuple[str, bool]:
    """A proto2 ``string`` field as text, and whether it had to be repaired.

    proto2 does not make a sender check UTF-8, and the upb runtime hands such a field back as ``bytes``
    instead of ``str``. Every decoder passes its strings through here: invalid bytes become U+FFFD (the same
    bytes always give the same text, so two packets from one sender still compare equal), and the caller
    counts the repair rather than refusing the whole packet for a name.
    """
    if isinstance(value, str):
        return value, False
    return value.decode("utf-8", errors="replace"), True
