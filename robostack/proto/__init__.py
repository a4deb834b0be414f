"""The SSL wire schemas: ``.proto`` sources and the Python code protoc generated from them (committed).

Only the adapters (``robostack.vision``, ``robostack.referee``, ``robostack.ssllog``) import this package; the
rest of the stack sees dataclasses in SI units. The schemas are written from the field tables in
shared/reference/ssl_protocols.md (proto2, no package except the 2014 legacy files). Regenerate with
``python -m tools.gen_protos``; a test regenerates into a temporary folder and compares.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from google.protobuf.message import DecodeError as ProtobufDecodeError
from google.protobuf.message import Message

from robostack.errors import DecodeError

M = TypeVar("M", bound=Message)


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
) -> M:
    """Parse one datagram into ``message`` with the rejections every wire adapter shares.

    Raises ``error`` with kind ``empty`` (zero bytes), ``not_protobuf`` (the parser refused it) or
    ``missing_required`` (a proto2 required field is absent). ``before_completeness`` runs in between, for a
    check that must name a cause before the generic "missing" (the Referee's closed enums).
    """
    if not datagram:
        raise error("empty", "zero-length datagram")
    try:
        message.ParseFromString(datagram)
    except ProtobufDecodeError as problem:
        raise error("not_protobuf", f"{len(datagram)} bytes: {problem}") from problem
    if before_completeness is not None:
        before_completeness(message)
    if not message.IsInitialized():
        raise error("missing_required", ", ".join(missing_fields(message)))
    return message
