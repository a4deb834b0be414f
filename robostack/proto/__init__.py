"""The SSL wire schemas: ``.proto`` sources and the Python code protoc generated from them (committed).

Only the adapters (``robostack.vision``, ``robostack.referee``, ``robostack.ssllog``) import this package; the
rest of the stack sees dataclasses in SI units. The schemas are written from the field tables in
shared/reference/ssl_protocols.md (proto2, no package except the 2014 legacy files). Regenerate with
``python -m robostack.proto.regenerate``; a test regenerates into a temporary folder and compares.
"""

from __future__ import annotations

from google.protobuf.message import Message


def missing_fields(message: Message) -> list[str]:
    """The dotted paths of the required fields ``message`` lacks (proto2; empty when it is complete)."""
    # FindInitializationErrors is public protobuf API that the stubs leave out.
    errors: list[str] = message.FindInitializationErrors()  # type: ignore[attr-defined]
    return errors
