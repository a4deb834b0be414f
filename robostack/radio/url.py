"""``open_link(url, clock=...)``: the backend is chosen by the URL's scheme from a table, imported lazily.

=================================  ==================================================================
``loop://``                        pyserial loopback: every frame sent comes back (tests, ``ping``)
``socket://host:port``             pyserial TCP client (a base-station bridge, a sim transceiver)
``/dev/ttyUSB0?baud=921600``       a serial device or pty path; ``serial:///dev/ttyUSB0?baud=...`` too
``spy://``, ``rfc2217://``, ...    any other pyserial URL handler
``can://virtual/<channel>``        python-can virtual bus (in-process)
``pair://<name>``                  an in-process serial cable; the other end is ``pair.open_end(url)``
``can://socketcan/can0``           python-can socketcan; ``can://<interface>/<channel>?bitrate=...``
=================================  ==================================================================

A URL mistake is a ``ConfigError`` naming the URL, the part that is wrong and what was expected; a port or bus
that does not open is a ``LinkError``.
"""

from __future__ import annotations

import importlib
from typing import Any
from urllib.parse import parse_qsl, urlsplit

from robostack.errors import ConfigError
from robostack.radio.errors import LinkError
from robostack.radio.link import RadioLink
from robostack.radio.stats import Clock

# scheme -> (module, opener). "" is a bare device path.
BACKENDS: dict[str, tuple[str, str]] = {
    "": ("robostack.radio.url", "open_serial"),
    "serial": ("robostack.radio.url", "open_serial"),
    "loop": ("robostack.radio.url", "open_serial"),
    "socket": ("robostack.radio.url", "open_serial"),
    "spy": ("robostack.radio.url", "open_serial"),
    "rfc2217": ("robostack.radio.url", "open_serial"),
    "hwgrep": ("robostack.radio.url", "open_serial"),
    "alt": ("robostack.radio.url", "open_serial"),
    "can": ("robostack.radio.url", "open_can"),
    "pair": ("robostack.radio.pair", "open_pair"),
}

DEFAULT_BAUD = 921_600
SERIAL_WRITE_TIMEOUT = 0.1


def check_url(url: str) -> str:
    """The scheme of ``url`` ("" for a device path), or a ``ConfigError`` if no backend takes it.

    Only what can be known without opening: the rest of the URL is each backend's to parse when it opens.
    """
    scheme = url.split("://", 1)[0].lower() if "://" in url else ""
    if scheme not in BACKENDS:
        schemes = ", ".join(f"{name}://" for name in BACKENDS if name)
        raise ConfigError(url, "scheme", f"a device path or one of {schemes}", scheme)
    if not url.strip():
        raise ConfigError("url", "", "a serial device path or URL, e.g. loop:// or can://virtual/ch0", url)
    return scheme


def open_link(url: str, *, clock: Clock, **options: Any) -> RadioLink:
    """Open the link ``url`` names. ``options`` go to ``RadioLink`` (queue_size, loss_timeout, ...)."""
    module, opener = BACKENDS[check_url(url)]
    open_backend = getattr(importlib.import_module(module), opener)
    link: RadioLink = open_backend(url, clock=clock, **options)
    return link


def _int(url: str, key: str, text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise ConfigError(url, key, "an integer", text) from None
    if value <= 0:
        raise ConfigError(url, key, "a positive integer", text)
    return value


def open_serial(url: str, *, clock: Clock, **options: Any) -> RadioLink:
    import serial

    from robostack.radio.serial_link import SerialLink

    parts = urlsplit(url)
    query = dict(parse_qsl(parts.query, keep_blank_values=True))
    baud = _int(url, "baud", query.pop("baud")) if "baud" in query else DEFAULT_BAUD
    if parts.scheme in ("", "serial"):  # a device: our query keys only; pyserial gets the path
        if query:
            raise ConfigError(url, next(iter(query)), "no query keys but baud")
        target = parts.path if parts.scheme else url.split("?", 1)[0]
        if not target:
            raise ConfigError(url, "path", "a device path, e.g. serial:///dev/ttyUSB0")
    else:  # a pyserial URL handler: it parses the rest of its own query
        rest = "&".join(f"{key}={value}" for key, value in query.items())
        target = url.split("?", 1)[0] + (f"?{rest}" if rest else "")
    try:
        port = serial.serial_for_url(target, baudrate=baud, timeout=0, write_timeout=SERIAL_WRITE_TIMEOUT)
    except ValueError as error:
        raise ConfigError(url, "url", f"a valid pyserial URL ({error})") from error
    except (serial.SerialException, OSError) as error:
        raise LinkError(f"{url}: cannot open: {error}") from error
    try:
        return SerialLink(port, url, clock=clock, **options)
    except (serial.SerialException, OSError) as error:
        port.close()
        raise LinkError(f"{url}: cannot write: {error}") from error
    except BaseException:
        port.close()
        raise


def _option(text: str) -> object:
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    try:
        return int(text)
    except ValueError:
        return text


def open_can(url: str, *, clock: Clock, **options: Any) -> RadioLink:
    import can

    from robostack.radio.can_link import CanLink

    parts = urlsplit(url)
    interface, channel = parts.netloc, parts.path.lstrip("/")
    if not interface:
        raise ConfigError(url, "interface", "can://<interface>/<channel>, e.g. can://virtual/ch0")
    if interface not in can.VALID_INTERFACES:
        raise ConfigError(
            url, "interface", f"a python-can interface ({', '.join(sorted(can.VALID_INTERFACES))})", interface
        )
    if not channel:
        raise ConfigError(url, "channel", "can://<interface>/<channel>, e.g. can://socketcan/can0")
    kwargs: dict[str, Any] = {
        key: _option(value) for key, value in parse_qsl(parts.query, keep_blank_values=True)
    }
    try:
        bus = can.Bus(interface=interface, channel=channel, **kwargs)
    except (can.CanError, OSError, ImportError, TypeError, ValueError) as error:
        raise LinkError(f"{url}: cannot open: {error}") from error
    try:
        return CanLink(bus, url, clock=clock, **options)
    except BaseException:
        bus.shutdown()
        raise
