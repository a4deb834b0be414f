"""The live view: a Foxglove WebSocket server on 127.0.0.1 that advertises the recording's channels with their
schemas, sends a subscribed viewer what the stack records, makes nothing nobody watches, and drops (counting)
rather than wait; the tee that feeds it and the file at once; ``robostack sim --foxglove``."""

from __future__ import annotations

import base64
import json
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.reader import make_reader

from robostack.model.world import TeamColor
from robostack.recording import Tee, channels
from robostack.recording.live import LiveView, LiveViewError
from robostack.recording.schemas import RADIO_LINK, SCENE
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.pacing import Pacer
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from tests.recording.foxglove_ws import Viewer

PREFIX = "/yellow"


def _live_with_channels() -> tuple[LiveView, dict[str, int]]:
    live = LiveView.start(0)
    handles = {PREFIX + topic: live.channel(PREFIX + topic, spec) for topic, spec in channels().items()}
    return live, handles


def test_the_server_advertises_every_channel_with_its_schema() -> None:
    live, _ = _live_with_channels()
    with live, Viewer(live.port) as viewer:
        assert live.port > 0
        assert viewer.subprotocol == "foxglove.sdk.v1"
        info, advertised = viewer.channels({PREFIX + topic for topic in channels()})
    assert info["name"] == "robostack"
    for topic, spec in channels().items():
        channel = advertised[PREFIX + topic]
        assert channel["encoding"] == spec.message_encoding
        assert channel["schemaName"] == spec.schema_name
        assert channel["schemaEncoding"] == spec.schema_encoding
        # The protocol carries a binary schema (a FileDescriptorSet) in base64, a JSON schema as text.
        schema = channel["schema"]
        sent = base64.b64decode(schema) if spec.schema_encoding == "protobuf" else schema.encode()
        assert sent == spec.schema_data, topic


def test_the_server_listens_on_loopback_only() -> None:
    with LiveView.start(0) as live:
        listening = _listening_addresses(live.port)
    if listening is None:
        pytest.skip("no /proc/net/tcp here to read the listening address from")
    assert listening == ["0100007F"]  # 127.0.0.1, little-endian hex, and nothing else


def _listening_addresses(port: int) -> list[str] | None:
    try:
        lines = Path("/proc/net/tcp").read_text().splitlines()[1:]
    except OSError:
        return None
    found = []
    for line in lines:
        local, state = line.split()[1], line.split()[3]
        address, _, hex_port = local.partition(":")
        if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
            found.append(address)
    return found


def test_a_subscribed_viewer_receives_the_message_with_its_log_time() -> None:
    live, handles = _live_with_channels()
    topic = PREFIX + SCENE
    with live, Viewer(live.port) as viewer:
        _, advertised = viewer.channels({topic})
        viewer.subscribe({7: advertised[topic]["id"]})
        deadline = time.monotonic() + 5.0
        while not live._channels[handles[topic]].has_sinks():  # the subscription reaches the server
            assert time.monotonic() < deadline, "the subscription never arrived"
            time.sleep(0.01)
        assert live.record(handles[topic], 1_230_000_000, lambda: b"scene bytes")
        subscription, log_time, payload = viewer.message(time.monotonic() + 5.0)
    assert (subscription, log_time, payload) == (7, 1_230_000_000, b"scene bytes")
    assert live.sent == 1


def test_nothing_is_made_for_a_channel_nobody_watches() -> None:
    made: list[int] = []

    def make() -> bytes:
        made.append(1)
        return b"x"

    live, handles = _live_with_channels()
    with live:
        for _ in range(5):
            assert live.record(handles[PREFIX + SCENE], 0, make)
    assert made == []
    assert (live.unwatched, live.sent, live.dropped) == (5, 0, 0)


def test_a_full_queue_drops_and_counts_and_never_waits() -> None:
    live = LiveView.start(0, queue_size=3)
    topic = PREFIX + SCENE
    handle = live.channel(topic, channels()[SCENE])
    release = threading.Event()
    with live, Viewer(live.port) as viewer:
        _, advertised = viewer.channels({topic})
        viewer.subscribe({1: advertised[topic]["id"]})
        while not live._channels[handle].has_sinks():
            time.sleep(0.01)

        def slow() -> bytes:  # holds the live thread
            release.wait(5.0)
            return b"slow"

        live.record(handle, 0, slow)
        while len(live._queue):
            time.sleep(0.001)
        start = time.perf_counter()
        taken = [live.record(handle, t, b"x") for t in range(10)]
        elapsed = time.perf_counter() - start
        release.set()
    assert taken == [True] * 3 + [False] * 7
    assert live.dropped == 7
    assert elapsed < 0.05


def test_a_taken_port_is_one_error() -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        with pytest.raises(LiveViewError, match=r"cannot listen on 127\.0\.0\.1"):
            LiveView.start(taken.getsockname()[1])
    with pytest.raises(LiveViewError, match="expected a TCP port"):
        LiveView.start(70_000)


class ListSink:
    """A sink that keeps what it is given and makes each message function at once."""

    def __init__(self) -> None:
        self.dropped = 0
        self.topics: list[str] = []
        self.messages: list[tuple[int, int, bytes]] = []

    def channel(self, topic: str, spec: object) -> int:
        self.topics.append(topic)
        return len(self.topics) - 1

    def record(self, channel: int, log_time_ns: int, payload: bytes | object) -> bool:
        data = payload if isinstance(payload, bytes) else payload()  # type: ignore[operator]
        self.messages.append((channel, log_time_ns, data))
        return True


def test_the_tee_makes_each_message_once_for_every_sink() -> None:
    first, second = ListSink(), ListSink()
    first.dropped = 4
    tee = Tee(first, second)
    spec = channels()[SCENE]
    second.channel("/other", spec)  # the sinks' handles need not agree
    handle = tee.channel("/a", spec)
    assert tee.channel("/a", spec) == handle
    calls: list[int] = []

    def make() -> bytes:
        calls.append(1)
        return b"made"

    assert tee.record(handle, 5, make)
    assert calls == [1]
    assert first.messages == [(0, 5, b"made")]
    assert second.messages == [(1, 5, b"made")]
    assert tee.dropped == 4  # the first sink's: the file's


def test_a_match_feeds_the_file_and_the_live_view_at_once(tmp_path: Path) -> None:
    path = tmp_path / "match.mcap"
    options = MatchOptions(MATCHES["2v2"], duration_s=0.5, seed=1)
    with LiveView.start(0) as live:
        teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: OrderedTeam()}
        with InProcessMatch(options, teams, record=str(path), live=live) as match:
            match.run()
        with Viewer(live.port) as viewer:  # a viewer that comes late still sees every channel advertised
            _, advertised = viewer.channels(
                {f"/{team}{topic}" for team in ("yellow", "blue") for topic in channels()}
            )
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    topics = {channel.topic for channel in summary.channels.values()}
    # the file registers a channel with its first message; a match's links never change (no /radio/link)
    assert topics == set(advertised) - {f"/{team}{RADIO_LINK}" for team in ("yellow", "blue")}
    assert live.unwatched > 0 and live.dropped == 0


def test_a_viewer_watching_a_match_gets_the_very_messages_of_the_file(tmp_path: Path) -> None:
    path, topic = tmp_path / "match.mcap", "/yellow" + SCENE
    options = MatchOptions(MATCHES["2v2"], duration_s=1.0, seed=1)
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: OrderedTeam()}
    with (
        LiveView.start(0) as live,
        InProcessMatch(options, teams, record=str(path), live=live) as match,
        Viewer(live.port) as viewer,
    ):
        _, advertised = viewer.channels({topic})
        viewer.subscribe({3: advertised[topic]["id"]})
        deadline = time.monotonic() + 5.0
        while not live._channels[live._topics[topic]].has_sinks():
            assert time.monotonic() < deadline, "the subscription never arrived"
            time.sleep(0.01)
        match.run()
        seen: list[tuple[int, bytes]] = []
        while len(seen) < 100:  # one scene a tick
            subscription, log_time, payload = viewer.message(time.monotonic() + 5.0)
            assert subscription == 3
            seen.append((log_time, payload))
    with path.open("rb") as stream:
        recorded = [
            (message.log_time, message.data)
            for _, _, message in make_reader(stream).iter_messages(topics=[topic], log_time_order=False)
        ]
    assert seen == recorded[: len(seen)] and len(recorded) == 100
    assert any(SceneUpdate.FromString(payload).entities for _, payload in seen)  # the field, robots, ball


def test_ctrl_c_while_watching_ends_the_match_with_a_report_and_a_finished_file(tmp_path: Path) -> None:
    path = tmp_path / "watched.mcap"
    argv = [sys.executable, "-m", "robostack.cli", "sim", "--match", "2v2", "--duration", "60", "--json"]
    argv += ["--foxglove", "0", "--record", str(path)]
    with subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as process:
        assert process.stderr is not None
        line = process.stderr.readline()  # the live view's line: the match has started
        assert "live view on ws://127.0.0.1:" in line
        time.sleep(1.0)
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=30)
    assert process.returncode == 0, err
    report = json.loads(out)
    assert 0.5 < report["sim_time_s"] < 30  # real time: about the second it was watched
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None and summary.statistics is not None  # finished, indexed
    assert summary.statistics.message_count == report["recording"]["messages"]


def test_the_pacer_waits_for_the_wall_clock() -> None:
    now = [100.0]
    slept: list[float] = []

    def sleep(seconds: float) -> None:
        slept.append(seconds)
        now[0] += seconds

    pacer = Pacer(2.0, 10.0, clock=lambda: now[0], sleep=sleep)
    pacer.wait(11.0)  # 1 sim s at 2x: due 0.5 s after the start
    assert slept == [0.5]
    now[0] += 3.0  # a stall: behind, so no sleep
    pacer.wait(11.5)
    assert slept == [0.5]
    Pacer(float("inf"), clock=lambda: now[0], sleep=sleep).wait(1e9)
    assert slept == [0.5]
    with pytest.raises(ValueError, match="speed"):
        Pacer(0.0)


def test_sim_foxglove_serves_the_match_and_reports(capsys: pytest.CaptureFixture[str]) -> None:
    from robostack.cli import main

    argv = ["sim", "--match", "2v2", "--duration", "0.3", "--yellow", "order", "--foxglove", "0", "--json"]
    assert main([*argv, "--speed", "inf"]) == 0
    out, err = capsys.readouterr()
    report = json.loads(out)
    assert report["live"]["port"] > 0 and report["live"]["dropped"] == 0
    assert f"ws://127.0.0.1:{report['live']['port']}" in err
    start = time.perf_counter()
    assert main(argv) == 0  # real time by default with --foxglove
    assert time.perf_counter() - start >= 0.3
    capsys.readouterr()


def test_sim_foxglove_refuses_a_bad_port_or_speed(capsys: pytest.CaptureFixture[str]) -> None:
    from robostack.cli import main

    with pytest.raises(SystemExit) as exit_info:
        main(["sim", "--foxglove", "99999"])
    assert exit_info.value.code == 2
    with pytest.raises(SystemExit) as exit_info:
        main(["sim", "--speed", "0"])
    assert exit_info.value.code == 2
    assert "--speed" in capsys.readouterr().err
