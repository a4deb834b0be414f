"""Public home of robostack's errors: one root, leaves that also inherit the matching builtin."""

from robostack.core.errors import ConfigError, NoAdmissibleActionError, RobostackError

__all__ = ["ConfigError", "NoAdmissibleActionError", "RobostackError"]
