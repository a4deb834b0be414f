"""Public home of robostack's errors: one root, leaves that also inherit the matching builtin."""

from __future__ import annotations

from robostack.core.errors import ConfigError, NoAdmissibleActionError, RobostackError


class DecodeError(RobostackError, ValueError):
    """A datagram or record that an adapter refuses: malformed, truncated, hostile or absurd.

    ``kind`` is a short stable word ("not_protobuf", "missing_required", "non_finite", ...) that receivers
    count by, so a field operator sees *what* is wrong with the input without reading a log of every packet.
    """

    def __init__(self, kind: str, detail: str) -> None:
        self.kind = kind
        self.detail = detail
        super().__init__(f"{kind}: {detail}")


__all__ = ["ConfigError", "DecodeError", "NoAdmissibleActionError", "RobostackError"]
