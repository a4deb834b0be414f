"""``sim serve --sync-port``: a stepped match from another process over TCP on 127.0.0.1, byte-identical twice,
and the port under bad input (garbage, truncated, wrong type, absurd lengths, a second client): 0 crashes and
every refusal counted."""

from __future__ import annotations

import hashlib
import json
import random
import socket
import subprocess
import sys
from collections.abc import Iterator

import pytest

from robostack.model.world import TeamColor
from robostack.proto.ssl_simulation_synchronous_pb2 import SimulationSyncResponse
from robostack.referee.codec import decode_referee
from sim.runner import MATCHES, MatchOptions
from sim.sync_server import SyncServer, frame, split
from tests.sim.test_simproto import command, local
from tests.sim.test_simproto_sync import request
from tests.wire import f32, nested, varint

LOOPBACK = "127.0.0.1"


class Client:
    """A blocking TCP client of the sync port that reads whole delimited responses."""

    def __init__(self, port: int) -> None:
        self.sock = socket.create_connection((LOOPBACK, port), timeout=10.0)
        self.buffer = bytearray()

    def send(self, data: bytes) -> None:
        self.sock.sendall(data)

    def read(self) -> bytes | None:
        """The next response's bytes, or ``None`` when the server closed the connection (a close with our bytes
        unread in its buffer arrives as a reset)."""
        while (payload := split(self.buffer)) is None:
            try:
                data = self.sock.recv(65_536)
            except ConnectionResetError:
                return None
            if not data:
                return None
            self.buffer += data
        return payload

    def close(self) -> None:
        self.sock.close()


# -- in process: the server polled here, the client a socket -------------------------------------------------


@pytest.fixture
def server() -> Iterator[SyncServer]:
    with SyncServer(
        MatchOptions(MATCHES["2v2"], camera="ideal"), port=0, team=TeamColor.BLUE, referee_port=None
    ) as s:
        yield s


def pump(server: SyncServer, client: Client, data: bytes) -> SimulationSyncResponse | None:
    """Send ``data``, poll the server until the client has a response or the connection closed."""
    client.send(data)
    client.sock.settimeout(0.0)
    try:
        for _ in range(200):
            server.poll(0.01)
            try:
                answer = client.read()
            except BlockingIOError:
                continue
            return None if answer is None else SimulationSyncResponse.FromString(answer)
    finally:
        client.sock.settimeout(10.0)
    raise AssertionError("no response and no close within 200 polls")


def closed(server: SyncServer, client: Client, data: bytes) -> bool:
    """Send ``data`` (and close our side when ``data`` is a cut message): has the server closed the connection?"""
    return pump(server, client, data) is None


GOOD = frame(request(0.02, command(1, local(1.0, 0.0, 0.0))))


def test_bad_messages_are_answered_with_an_error_and_the_connection_goes_on(server):
    client = Client(server.port)
    try:
        cases = {
            "DECODE_FAILED": frame(b"\xff\xff\xff"),
            "WRONG_MESSAGE": frame(nested(1, nested(1, f32(1, 1.0)))),  # a SimulatorCommand
            "BAD_SIM_STEP": frame(request(float("nan"))),
        }
        for code, data in cases.items():
            response = pump(server, client, data)
            assert response is not None and [e.code for e in response.robot_control_response.errors] == [code]
        response = pump(server, client, GOOD)
        assert response is not None and len(response.detection) == 2
    finally:
        client.close()
    assert server.stepper.counts["requests"] == 4
    assert {k: n for k, n in server._refusals().items() if n} == dict.fromkeys(cases, 1)


@pytest.mark.parametrize(
    ("data", "kind"),
    [
        (varint(2**40), "too_large"),
        (b"\xff" * 11, "bad_length_prefix"),
    ],
)
def test_a_broken_stream_closes_the_connection_and_the_next_client_goes_on(server, data: bytes, kind: str):
    client = Client(server.port)
    try:
        assert closed(server, client, data)
    finally:
        client.close()
    assert server.counts[kind] == 1
    again = Client(server.port)
    try:
        assert pump(server, again, GOOD) is not None
    finally:
        again.close()


def test_a_client_leaving_inside_a_message_is_counted_as_truncated(server):
    client = Client(server.port)
    client.send(GOOD[:-3])
    client.sock.shutdown(socket.SHUT_WR)
    try:
        for _ in range(100):
            server.poll(0.01)
            if server.counts["truncated"]:
                break
    finally:
        client.close()
    assert server.counts["truncated"] == 1 and server.field.world.steps == 0


def test_a_second_client_is_refused_while_the_first_keeps_the_field(server):
    first = Client(server.port)
    try:
        assert pump(server, first, GOOD) is not None
        second = Client(server.port)
        try:
            assert closed(server, second, GOOD)
        finally:
            second.close()
        assert server.counts["second_client"] == 1
        assert pump(server, first, GOOD) is not None
    finally:
        first.close()
    assert server.field.world.steps == 20


def test_random_streams_never_stop_the_server_and_every_refusal_is_counted(server):
    rng = random.Random(7)
    closes = 0
    for index in range(60):
        client = Client(server.port)
        try:
            shape = index % 4
            if shape == 0:  # raw garbage
                data = rng.randbytes(rng.randrange(1, 64))
            elif shape == 1:  # a framed message of garbage
                data = frame(rng.randbytes(rng.randrange(0, 64)))
            elif shape == 2:  # a good request with one byte flipped
                flipped = bytearray(GOOD)
                flipped[rng.randrange(len(flipped))] ^= 1 << rng.randrange(8)
                data = bytes(flipped)
            else:  # an absurd length
                data = varint(rng.randrange(65_537, 2**63))
            client.send(data)
            client.sock.shutdown(socket.SHUT_WR)
            client.sock.settimeout(0.0)
            for _ in range(100):
                server.poll(0.005)
                try:
                    while client.read() is not None:  # the answers to what was framed, then the close
                        pass
                except BlockingIOError:
                    continue
                closes += 1
                break
        finally:
            client.close()
    assert closes == 60  # every connection ended by the server (the client shut its side down)
    refusals = sum(server._refusals().values())
    framing = sum(server.counts[k] for k in ("too_large", "bad_length_prefix", "truncated"))
    assert framing >= 15 and refusals >= framing  # the absurd lengths alone, and every one counted
    last = Client(server.port)
    try:
        assert pump(server, last, GOOD) is not None
    finally:
        last.close()


# -- from another process: `robostack sim serve --sync-port 0` ------------------------------------------------


def _serve(duration: float, *extra: str) -> subprocess.Popen[str]:
    argv = [sys.executable, "-m", "robostack.cli", "sim", "serve", "--sync-port", "0", "--duration", str(duration),
            "--seed", "2", "--camera", "realistic", *extra]  # fmt: skip
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stepped_match(requests: int, step: float) -> tuple[str, int, list[bytes]]:
    """Serve a field in another process, step it ``requests`` times with robot commands; the responses' hash,
    the server's exit code and the Referee datagrams it sent."""
    referee = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    referee.bind((LOOPBACK, 0))
    referee.settimeout(0.5)
    server = _serve(requests * step, "--referee-port", str(referee.getsockname()[1]))
    digest, datagrams = hashlib.sha256(), []
    try:
        assert server.stdout is not None
        info = json.loads(server.stdout.readline())
        client = Client(info["sync"]["port"])
        try:
            for index in range(requests):
                turn = 0.5 if index % 50 < 25 else -0.5
                control = command(0, local(0.3, 0.0, 0.0)) + command(1, local(1.0, 0.2, turn))
                client.send(frame(request(step, control)))
                answer = client.read()
                assert answer is not None, f"closed at request {index}"
                digest.update(frame(answer))
        finally:
            client.close()
        server.wait(timeout=30)  # it stops by itself: --duration of sim time was stepped
        while True:
            try:
                datagrams.append(referee.recv(65_536))
            except TimeoutError:
                break
    finally:
        if server.poll() is None:
            server.kill()
        server.communicate(timeout=10)
        referee.close()
    return digest.hexdigest(), server.returncode, datagrams


def test_a_stepped_match_from_another_process_gives_the_same_bytes_twice():
    first = stepped_match(150, 0.02)
    second = stepped_match(150, 0.02)
    assert first[1] == second[1] == 0
    assert first[0] == second[0]
    assert first[2] == second[2] and len(first[2]) == 31  # 3 s of sim time at 10 Hz, the first at 0
    assert decode_referee(first[2][-1]).packet_timestamp == pytest.approx(1.7e9 + 3.0)


@pytest.mark.slow
def test_a_long_fuzz_of_the_served_sync_port_from_another_process():
    server = _serve(1.0)
    rng = random.Random(11)
    try:
        assert server.stdout is not None
        port = json.loads(server.stdout.readline())["sync"]["port"]
        for index in range(1500):
            client = Client(port)
            try:
                kind = index % 5
                if kind == 0:
                    data = rng.randbytes(rng.randrange(1, 2048))
                elif kind == 1:
                    data = frame(rng.randbytes(rng.randrange(0, 512)))
                elif kind == 2:
                    data = frame(request(rng.choice([-1.0, 1e9, float("inf"), float("nan")])))
                elif kind == 3:
                    data = GOOD[: rng.randrange(1, len(GOOD))]
                else:
                    data = varint(rng.randrange(65_537, 2**64))
                client.send(data)
                client.sock.shutdown(socket.SHUT_WR)
                while client.read() is not None:  # answers to what was framed, then the server's close
                    pass
            except BrokenPipeError:  # it closed while we were sending
                pass
            finally:
                client.close()
        last = Client(port)
        try:
            for _ in range(50):  # 50 × 0.02 s: the --duration, so the server stops by itself
                last.send(GOOD)
                assert last.read() is not None
        finally:
            last.close()
        server.wait(timeout=30)
    finally:
        if server.poll() is None:
            server.kill()
        _, errors = server.communicate(timeout=10)
    assert server.returncode == 0, errors
    assert "Traceback" not in errors and "sync port" in errors  # the refusals' summary at close


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--sync-port", "70000"], "--sync-port: expected a TCP port 0..65535"),
        (["--sync-port", "0", "--fault", "halt@1"], "--fault: not with --sync-port"),
        (["--sync-port", "0", "--grsim-port", "20011"], "--grsim-port: not with --sync-port"),
        (["--sync-port", "0", "--tournament"], "--tournament: not with --sync-port"),
        (["--sync-port", "0", "--duration", "-1"], "--duration"),
        (["--sync-port", "0", "--sync-team", "red"], "--sync-team"),
    ],
)
def test_sync_options_name_the_flag_on_one_line(capsys: pytest.CaptureFixture[str], argv, expected: str):
    from tests.cli.test_bad_arguments import _one_line

    _one_line(capsys, ["sim", "serve", *argv], expected)
