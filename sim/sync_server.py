"""``robostack sim serve --sync-port P``: the simulated field stepped by one client over TCP on 127.0.0.1.

The transport the ssl-simulation-protocol Readme suggests, as the game controller's TCP ports frame it: every
message in both directions is prefixed by its length as an unsigned varint (protobuf's delimited format). Each
``SimulationSyncRequest`` is answered by one ``SimulationSyncResponse`` (``sim.simproto_sync``), in order.

In this mode the field does not free-run: it moves only when a request asks, and nothing reads the wall clock
for it. Vision goes only into the responses (no SSL-Vision datagrams). The game controller referees the stepped
field as usual and its Referee datagrams still go to ``referee_port`` on 127.0.0.1, stamped with sim time, as they
come due (10 per second of sim time): the sync protocol has no place for them. The base stations are not
offered: the robots of the served team move by the requests' ``robot_control`` only, and the other team's stand
(a radio or the UDP simulation ports beside the stepping client would move the world between two requests, on
the wall clock).

One client at a time: a second connection while one is open is accepted and closed at once (counted,
``second_client``); after the first leaves, the next one continues the same field. Bad input on the stream
never stops the server: a length prefix that is not a varint of at most 10 bytes (``bad_length_prefix``), a
length over :data:`MAX_REQUEST_BYTES` (``too_large``), or a connection that ends inside a message
(``truncated``) closes that connection, since the stream cannot be trusted after; a message that is framed but
not a usable request is refused inside its response and the connection goes on (``sim.simproto_sync``). Each
kind is counted and logged at a bounded rate.
"""

from __future__ import annotations

import logging
import math
import select
import socket
from collections import Counter

from robostack.model.world import TeamColor
from robostack.resources import Resource
from sim.input_summary import InputSummary
from sim.runner import MatchOptions, SimulatedField
from sim.simproto_sync import SyncStepper

log = logging.getLogger(__name__)

LOOPBACK = "127.0.0.1"
MAX_REQUEST_BYTES = 65_536
"""The longest request accepted: two full teams' commands and teleports are under 4 KiB."""
MAX_VARINT_BYTES = 10
"""A 64-bit varint's longest encoding."""
RECV_BYTES = 65_536
SEND_TIMEOUT_S = 5.0
"""How long a response may wait for a client that does not read before the connection is closed (the only wall
time in this mode: it decides nothing about the field)."""
LOG_EVERY = 1.0
"""Seconds of sim time between two log lines of the same kind."""


class FramingError(Exception):
    """The stream's framing is broken (kind ``bad_length_prefix`` or ``too_large``): close the connection."""

    def __init__(self, kind: str, detail: str) -> None:
        super().__init__(detail)
        self.kind = kind


def frame(payload: bytes) -> bytes:
    """``payload`` prefixed with its length as a varint (protobuf's delimited format)."""
    out, size = bytearray(), len(payload)
    while True:
        byte, size = size & 0x7F, size >> 7
        out.append(byte | (0x80 if size else 0))
        if not size:
            return bytes(out) + payload


def split(buffer: bytearray) -> bytes | None:
    """Take the first whole message out of ``buffer``; ``None`` while it is incomplete. Raises
    :class:`FramingError` when the prefix is not a varint of at most 10 bytes or asks for too many bytes."""
    size = 0
    for index in range(min(len(buffer), MAX_VARINT_BYTES)):
        byte = buffer[index]
        size |= (byte & 0x7F) << (7 * index)
        if not byte & 0x80:
            if size > MAX_REQUEST_BYTES:
                raise FramingError("too_large", f"a {size}-byte message, at most {MAX_REQUEST_BYTES}")
            end = index + 1 + size
            if len(buffer) < end:
                return None
            payload = bytes(buffer[index + 1 : end])
            del buffer[:end]
            return payload
    if len(buffer) >= MAX_VARINT_BYTES:
        raise FramingError("bad_length_prefix", f"{buffer[:MAX_VARINT_BYTES].hex()} is not a varint")
    return None


class SyncServer(Resource):
    """The stepped field on a TCP port of 127.0.0.1; see the module docstring. A context manager.

    ``port`` 0 picks a free one (:attr:`port`). :meth:`poll` waits up to ``timeout`` wall seconds for the
    client and answers every whole request that came; the caller loops (``robostack sim serve``).
    """

    def __init__(
        self, options: MatchOptions, *, port: int, team: TeamColor, referee_port: int | None = 10003
    ) -> None:
        self.field = SimulatedField(options)  # in-memory base stations, never ticked: no radio in this mode
        self.stepper = SyncStepper(self.field, team)
        self.referee_port = referee_port
        self.counts: Counter[str] = Counter()
        self.sent = {"responses": 0, "referee": 0}
        self._logged_at: dict[str, float] = {}
        self._client: socket.socket | None = None
        self._buffer = bytearray()
        self._listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.summary = InputSummary("sync port", self._refusals, lambda: self.field.time, log)
        try:
            self._listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self._listener.bind((LOOPBACK, port))
            self._listener.listen(4)
            self._listener.setblocking(False)
            self._sender.bind((LOOPBACK, 0))
        except BaseException:
            self.close()
            raise

    @property
    def port(self) -> int:
        return int(self._listener.getsockname()[1])

    @property
    def time(self) -> float:
        return self.field.time

    def info(self) -> dict[str, object]:
        """Where the client connects, which team it drives, where the Referee goes."""
        return {
            "sync": {"address": LOOPBACK, "port": self.port, "team": self.stepper.team.name.lower()},
            "referee": None
            if self.referee_port is None
            else {"address": LOOPBACK, "port": self.referee_port},
            "physics_hz": self.field.world.physics_hz,
        }

    def _refusals(self) -> dict[str, int]:
        stepped = {code: n for code, n in self.stepper.counts.items() if code != "requests"}
        return {**self.counts, **stepped}

    def poll(self, timeout: float) -> int:
        """Accept or refuse a connection, read, answer; returns the requests answered."""
        readable = [self._listener] + ([self._client] if self._client is not None else [])
        ready, _, _ = select.select(readable, [], [], timeout)
        answered = 0
        if self._listener in ready:
            self._accept()
        client = self._client
        if client is not None and client in ready:
            answered = self._read(client)
        self.summary.poll()
        return answered

    def _accept(self) -> None:
        try:
            connection, peer = self._listener.accept()
        except (BlockingIOError, InterruptedError):
            return
        except OSError as error:
            self._note("accept_failed", str(error))
            return
        if self._client is not None:
            self._note("second_client", f"{peer}: one client at a time, closed")
            connection.close()
            return
        connection.settimeout(SEND_TIMEOUT_S)
        self._client, self._buffer = connection, bytearray()

    def _read(self, client: socket.socket) -> int:
        try:
            data = client.recv(RECV_BYTES)
        except OSError as error:
            self._drop_client("receive_failed", str(error))
            return 0
        if not data:
            if self._buffer:
                self._drop_client(
                    "truncated", f"the client left inside a message ({len(self._buffer)} bytes)"
                )
            else:
                self._drop_client(None, "")
            return 0
        self._buffer += data
        answered = 0
        while self._client is client:
            try:
                payload = split(self._buffer)
            except FramingError as error:
                self._drop_client(error.kind, str(error))
                break
            if payload is None:
                break
            response = frame(self.stepper.handle(payload))
            self._send_referee()
            try:
                client.sendall(response)
            except OSError as error:  # it does not read (timeout) or is gone
                self._drop_client("send_failed", str(error))
                break
            self.sent["responses"] += 1
            answered += 1
        return answered

    def _send_referee(self) -> None:
        datagrams = self.stepper.take_referee()
        if self.referee_port is None:
            return
        for datagram in datagrams:
            try:
                self._sender.sendto(datagram, (LOOPBACK, self.referee_port))
            except OSError as error:
                self._note("referee_send_failed", str(error))
                continue
            self.sent["referee"] += 1

    def _drop_client(self, kind: str | None, detail: str) -> None:
        """Close the connection; ``kind`` names why, when it was a refusal (``None``: the client left)."""
        if kind is not None:
            self._note(kind, f"{detail}; connection closed")
        if self._client is not None:
            self._client.close()
        self._client, self._buffer = None, bytearray()

    def _note(self, kind: str, detail: str) -> None:
        """Count one refusal of ``kind`` and log it at a bounded rate per kind."""
        self.counts[kind] += 1
        now = self.field.time
        if not now - self._logged_at.get(kind, -math.inf) < LOG_EVERY:
            self._logged_at[kind] = now
            log.warning("sync port: %s (%d so far): %s", kind, self.counts[kind], detail)

    def _release(self) -> None:
        self.summary.close()
        if self._client is not None:
            self._client.close()
            self._client = None
        self._listener.close()
        self._sender.close()
        self.field.close()
