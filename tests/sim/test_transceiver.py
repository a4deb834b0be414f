"""The simulated base station (sim.transceiver): endpoints, the codec cross-check with C, faults, determinism."""

from __future__ import annotations

import itertools
import json
import subprocess
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_proto import RadioFrame, RobotCommand, Telemetry, TelemetryFrame, frames, jsonio
from firmware_proto.frames import MAX_WIRE
from robostack import cli
from robostack.errors import ConfigError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.radio import RadioLink, open_link
from robostack.radio.pair import cable_names, open_end
from sim.endpoints import PairEndpoint, open_endpoint
from sim.firmware import FirmwareConfig
from sim.transceiver import LinkFaults, Transceiver, TransceiverStats, _SerialSplitter
from sim.world import SimWorld
from tests.budgets import budgets
from tests.firmware_proto.conftest import fwproto_binary

__all__ = ["fwproto_binary"]

BLUE = TeamColor.BLUE
TICK = 0.01
_channels = itertools.count()


@pytest.fixture(autouse=True)
def no_leaks() -> Iterator[None]:
    before = set(cable_names())
    yield
    leaked = RadioLink.open_links()
    for link in leaked:
        link.close()
    assert not leaked, f"test left links open: {leaked}"
    assert set(cable_names()) <= before, "a test left a pair:// end open"


def field(*ids: int) -> SimWorld:
    world = SimWorld(FieldGeometry.division_b())
    for robot_id in ids:
        world.add_robot(BLUE, robot_id, -2.0 + robot_id * 0.5, 0.0, 0.0)
    return world


class Rig:
    """The in-process loop the runner will run: stack link → flush → transceiver tick → world step."""

    def __init__(self, world: SimWorld, transceiver: Transceiver) -> None:
        self.world, self.transceiver = world, transceiver
        self.link = open_link(transceiver.stack_url, clock=lambda: world.time, queue_size=16)
        self.telemetry: list[TelemetryFrame] = []
        self.pty = transceiver.stack_url.startswith("/dev/")

    def step(self, commands: list[RobotCommand]) -> int:
        before = self.transceiver.stats.frames_received
        seq = self.link.send(commands)
        assert self.link.flush(1.0)
        self.transceiver.tick(self.world.time)
        for _ in range(500):  # a pty hands the bytes over through the kernel: wait for the frame, bounded
            if not self.pty or self.transceiver.stats.frames_received > before:
                break
            time.sleep(0.001)
            self.transceiver.tick(self.world.time)
        self.world.step(TICK)
        for _ in range(250 if self.pty else 1):
            frame = self.link.recv(0.002 if self.pty else 0.0)
            while frame is not None:
                if isinstance(frame, TelemetryFrame):
                    self.telemetry.append(frame)
                frame = self.link.recv(0.0)
            if not self.pty or self.transceiver.stats.telemetry_sent == len(self.telemetry):
                break
        return seq

    def close(self) -> None:
        self.link.close()
        self.transceiver.close()


def robot(world: SimWorld, robot_id: int = 3) -> tuple[float, float, float]:
    truth = world.truth().robot(BLUE, robot_id)
    assert truth is not None
    return truth.x, truth.speed, truth.vx


@pytest.mark.parametrize("spec", ["memory", "pty", "can"])
def test_end_to_end_the_robot_moves_and_telemetry_echoes_the_seq(spec: str) -> None:
    spec = f"can://virtual/e2e-{next(_channels)}" if spec == "can" else spec
    world = field(3)
    rig = Rig(world, Transceiver(world, BLUE, endpoint=spec, telemetry_hz=50))
    try:
        seqs = [rig.step([RobotCommand(3, vx=1.0)]) for _ in range(100)]
        x, speed, _ = robot(world)
        assert speed == pytest.approx(1.0, abs=0.02) and x > -1.5 + 0.8
        stats = rig.transceiver.stats
        assert stats.frames_received == 100 and stats.commands_dispatched == 100 and not stats.errors
        assert len(rig.telemetry) == stats.telemetry_sent == 50
        # 50 Hz at a 100 Hz tick: every other tick, echoing the frame heard in that very tick
        assert [frame.telemetry.seq_echo for frame in rig.telemetry] == seqs[::2]
        rtt = rig.link.stats().rtt
        assert rtt is not None and rtt.samples == 50 and rtt.p50 == pytest.approx(TICK)
    finally:
        rig.close()
    rig.transceiver.close()  # safe twice


def test_closing_the_stack_link_stops_the_robots() -> None:
    world = field(3)
    rig = Rig(world, Transceiver(world, BLUE, endpoint="memory"))
    try:
        for _ in range(60):
            rig.step([RobotCommand(3, vx=2.0)])
        rig.link.close()  # sends stop frames to every robot
        for _ in range(9):  # 90 ms: before the watchdog could act, the stop flag brakes it
            rig.transceiver.tick(world.time)
            world.step(TICK)
        assert robot(world)[1] == pytest.approx(2.0 - 4.0 * 0.09, abs=0.05)  # at the 4 m/s² limit
        assert rig.transceiver.stats.frames_received == 63 and rig.transceiver.stats.watchdog_stops == 0
        for _ in range(50):
            rig.transceiver.tick(world.time)
            world.step(TICK)
        assert robot(world)[1] < 0.05
    finally:
        rig.close()


def test_radio_ping_against_a_transceiver_on_a_pty(capsys: pytest.CaptureFixture[str]) -> None:
    world = field(1)
    transceiver = Transceiver(world, BLUE, endpoint="pty", telemetry_hz=200)
    done = threading.Event()

    def serve() -> None:  # the base station in real time, bounded to 10 s
        start = time.monotonic()
        while not done.is_set() and time.monotonic() - start < 10.0:
            transceiver.tick(time.monotonic() - start)
            time.sleep(0.002)

    thread = threading.Thread(target=serve, name="sim-base-station")
    thread.start()
    try:
        code = cli.main(["radio", "ping", "--url", transceiver.stack_url, "--count", "3", "--timeout", "2"])
    finally:
        done.set()
        thread.join(15.0)
        transceiver.close()
    out = capsys.readouterr().out
    assert code == 0, out
    assert "3/3 answered" in out


@budgets(quick=40, long=2000)
def test_the_transceiver_accepts_exactly_what_the_c_codec_accepts(fwproto_binary: Path, budget: int) -> None:
    """Damaged streams through the base station and through ``fwproto stream`` (C): dozens, thousands slow."""
    rng = np.random.default_rng(5)
    world = field(*range(16))
    for case in range(budget):
        sent = []
        for seq in range(int(rng.integers(1, 6))):
            ids = rng.choice(16, size=int(rng.integers(0, 5)), replace=False)
            commands = tuple(RobotCommand(int(i), vx=float(rng.uniform(-3, 3)), omega=1.0) for i in ids)
            sent.append(frames.encode(RadioFrame(case * 8 + seq, commands)))
        stream = bytearray(b"".join(sent))
        for _ in range(int(rng.integers(0, 4))):
            stream[int(rng.integers(len(stream)))] ^= 1 << int(rng.integers(8))
        if rng.random() < 0.3:
            at = int(rng.integers(len(stream)))
            stream[at:at] = rng.integers(0, 256, size=int(rng.integers(1, 40)), dtype=np.uint8).tobytes()
        chunks = [bytes(stream[i : i + 17]) for i in range(0, len(stream), 17)]

        accepted: list[str] = []

        def tap(frame: RadioFrame, t: float, accepted: list[str] = accepted) -> None:
            accepted.append(jsonio.dumps(jsonio.to_json(frame)))

        transceiver = Transceiver(world, BLUE, endpoint="memory", on_frame=tap)
        stack_end = open_end(transceiver.stack_url)
        try:
            for chunk in chunks:
                stack_end.write(chunk)
                transceiver.tick(world.time)
            stats = transceiver.stats
        finally:
            stack_end.close()
            transceiver.close()
        c_out = subprocess.run(
            [str(fwproto_binary), "stream"],
            input="".join(chunk.hex() + "\n" for chunk in chunks),
            capture_output=True,
            text=True,
            timeout=30,
            check=True,
        ).stdout.splitlines()
        assert accepted == c_out[:-1], f"case {case}: {stream.hex()}"
        summary = json.loads(c_out[-1])
        assert summary == {"frames": stats.frames_received + stats.not_commands, "errors": dict(stats.errors)}


def test_measured_loss_matches_the_configured_rate() -> None:
    world = field(3)
    faults = LinkFaults(loss_rate=0.3)
    rig = Rig(world, Transceiver(world, BLUE, endpoint="memory", faults=faults, seed=11))
    try:
        for _ in range(2000):
            rig.step([RobotCommand(3)])
        stats = rig.transceiver.stats
    finally:
        rig.close()
    assert stats.faults["lost"] + stats.frames_received == 2000 + 1  # the opening 0x00 is a unit too
    assert stats.frames_received / 2000 == pytest.approx(0.7, abs=0.04)  # 4 standard deviations


def test_corruption_never_yields_a_command_that_was_not_sent() -> None:
    world = field(*range(6))
    rng = np.random.default_rng(3)
    heard: list[bytes] = []
    faults = LinkFaults(bit_error_rate=2e-3, corrupt_probability=0.2)
    transceiver = Transceiver(
        world, BLUE, endpoint="memory", faults=faults, seed=3, on_frame=lambda f, t: heard.append(f.pack())
    )
    rig = Rig(world, transceiver)
    sent: set[bytes] = set()
    try:
        for _ in range(1500):
            commands = [
                RobotCommand(i, vx=float(rng.uniform(-2, 2)), vy=float(rng.uniform(-2, 2))) for i in range(6)
            ]
            seq = rig.step(commands)
            sent.add(RadioFrame(seq, tuple(commands)).pack())
        stats = rig.transceiver.stats
    finally:
        rig.close()
    assert stats.faults["corrupted"] > 300 and stats.errors  # damage happened and the CRC saw it
    assert heard and set(heard) <= sent
    assert stats.frames_received == len(heard) < 1500


def first_moving(latency: float) -> float:
    world = field(3)
    rig = Rig(world, Transceiver(world, BLUE, endpoint="memory", faults=LinkFaults(extra_latency_s=latency)))
    try:
        for _ in range(40):
            rig.step([RobotCommand(3, vx=1.0)])
            if robot(world)[1] > 0.05:
                return world.time
    finally:
        rig.close()
    raise AssertionError("the robot never moved")


def test_extra_latency_delays_the_robots_response_by_that_time() -> None:
    assert first_moving(0.05) - first_moving(0.0) == pytest.approx(0.05, abs=1e-6)


def test_an_outage_kills_the_link_both_ways_and_it_comes_back() -> None:
    world = field(3)
    faults = LinkFaults(outages=((0.5, 0.8),))
    rig = Rig(world, Transceiver(world, BLUE, endpoint="memory", faults=faults, telemetry_hz=100))
    try:
        for _ in range(100):
            rig.step([RobotCommand(3, vx=1.0)])
        stats = rig.transceiver.stats
    finally:
        rig.close()
    assert stats.faults["outage"] == 30  # the frames of 0.50 .. 0.79 s
    assert stats.frames_received == 70 + 1 - 1  # the opening 0x00 carries no frame
    assert stats.telemetry_blocked == 30
    assert stats.watchdog_stops == 1
    assert robot(world)[1] > 0.5  # driving again


def test_the_same_seed_gives_the_same_run_and_another_seed_another() -> None:
    def run(seed: int) -> tuple[object, ...]:
        world = field(2, 3)
        faults = LinkFaults(loss_rate=0.2, bit_error_rate=1e-3, extra_latency_s=0.02)
        rig = Rig(world, Transceiver(world, BLUE, endpoint="memory", faults=faults, seed=seed))
        try:
            for i in range(300):
                rig.step([RobotCommand(2, vx=1.0, omega=float(i % 7) - 3.0), RobotCommand(3, vy=-1.0)])
            return (rig.transceiver.stats, world.truth(), [t.telemetry for t in rig.telemetry])
        finally:
            rig.close()

    assert run(1) == run(1)
    assert run(1) != run(2)


def test_bad_input_is_counted_and_never_stops_the_tick(caplog: pytest.LogCaptureFixture) -> None:
    world = field(3)
    with Transceiver(world, BLUE, endpoint="memory") as transceiver:
        stack_end = open_end(transceiver.stack_url)
        try:
            stack_end.write(bytes(range(1, 256)) * 3 + b"\x00\x00\x05\x01\x00")
            stack_end.write(frames.encode(RadioFrame(9, (RobotCommand(7, vx=1.0),))))  # nobody is robot 7
            stack_end.write(frames.encode(TelemetryFrame(Telemetry(3, 1))))
            transceiver.tick(0.0)
        finally:
            stack_end.close()
        stats = transceiver.stats
    assert stats.errors.get("oversized") and stats.errors.get("cobs")
    assert stats.unknown_robot == 1 and stats.not_commands == 1 and stats.frames_received == 1
    # each line opens with its kind, the name of its count
    assert any(m.startswith("unknown_robot: ") and "robot 7" in m for m in caplog.messages), caplog.messages


def test_firmware_follows_the_robots_on_the_field_of_its_colour() -> None:
    world = field(1, 2)
    world.add_robot(TeamColor.YELLOW, 1, 1.0, 1.0)
    with Transceiver(world, BLUE, endpoint="memory") as transceiver:
        assert sorted(transceiver.firmware) == [1, 2]
        world.remove_robot(BLUE, 2)
        world.add_robot(BLUE, 9, 0.0, 2.0)
        transceiver.tick(0.0)
        assert sorted(transceiver.firmware) == [1, 9]


@pytest.mark.parametrize("spec", ["loop://", "can://socketcan/can0", "tcp", "can://virtual/"])
def test_an_unknown_endpoint_is_a_config_error(spec: str) -> None:
    with pytest.raises(ConfigError):
        open_endpoint(spec)


def test_a_memory_endpoint_is_a_fresh_pair_each_time() -> None:
    a, b = open_endpoint("memory"), open_endpoint("memory")
    try:
        assert isinstance(a, PairEndpoint) and a.stack_url != b.stack_url
    finally:
        a.close()
        b.close()


@settings(max_examples=60)
@given(
    st.lists(st.integers(0, 15), min_size=1, max_size=12),
    st.lists(st.integers(1, 60), min_size=1, max_size=30),
    st.floats(-4.0, 4.0),
)
def test_any_chunking_of_a_stream_gives_the_frames_that_were_sent(
    ids: list[int], cuts: list[int], vx: float
) -> None:
    world = field(*range(16))
    sent = [RadioFrame(seq, (RobotCommand(robot_id, vx=round(vx, 3)),)) for seq, robot_id in enumerate(ids)]
    stream = b"".join(frames.encode(frame) for frame in sent)
    heard: list[RadioFrame] = []
    with Transceiver(world, BLUE, endpoint="memory", on_frame=lambda f, t: heard.append(f)) as transceiver:
        stack_end = open_end(transceiver.stack_url)
        try:
            at = 0
            for cut in itertools.cycle(cuts):
                if at >= len(stream):
                    break
                stack_end.write(stream[at : at + cut])
                at += cut
                transceiver.tick(world.time)
        finally:
            stack_end.close()
    assert heard == sent


@pytest.mark.parametrize(
    ("key", "faults"),
    [
        ("loss_rate", {"loss_rate": 1.5}),
        ("extra_latency_s", {"extra_latency_s": -0.1}),
        ("bit_error_rate", {"bit_error_rate": float("nan")}),
        ("outages", {"outages": ((2.0, 1.0),)}),
    ],
)
def test_bad_faults_name_their_key(key: str, faults: dict[str, object]) -> None:
    with pytest.raises(ConfigError, match=key):
        LinkFaults(**faults)  # type: ignore[arg-type]


def can_run(faults: LinkFaults) -> tuple[list[RadioFrame], list[RadioFrame], TransceiverStats]:
    world = field(1, 2)
    heard: list[RadioFrame] = []
    spec = f"can://virtual/faulty-{next(_channels)}"
    transceiver = Transceiver(
        world, BLUE, endpoint=spec, faults=faults, seed=4, on_frame=lambda f, t: heard.append(f)
    )
    rig = Rig(world, transceiver)
    sent: list[RadioFrame] = []
    try:
        for i in range(300):
            commands = [RobotCommand(1, vx=i / 1000), RobotCommand(2, vy=-i / 1000)]
            sent.append(RadioFrame(rig.step(commands), tuple(commands)))
        return sent, heard, rig.transceiver.stats
    finally:
        rig.close()


def test_on_can_a_corrupted_frame_is_retransmitted_by_the_controller() -> None:
    sent, heard, stats = can_run(LinkFaults(corrupt_probability=0.3))
    assert stats.faults["corrupted"] > 200  # of 900 CAN frames
    assert heard == sent and not stats.errors


def test_on_can_lost_frames_never_yield_a_command_that_was_not_sent() -> None:
    sent, heard, stats = can_run(LinkFaults(loss_rate=0.2))
    assert stats.errors.get("length")  # a header whose commands were lost is incomplete
    commands_sent = {command for frame in sent for command in frame.commands}
    assert heard and all(command in commands_sent for frame in heard for command in frame.commands)
    # The CAN mapping can pair a header with the commands of a later frame when frames in between are lost
    # (SPEC.md §6 assembles by count); each command is genuine, the seq may be an earlier frame's.
    assert stats.frames_received == len(heard) < 300


@pytest.mark.parametrize(
    ("key", "kwargs"),
    [
        ("telemetry_hz", {"telemetry_hz": 0.0}),
        ("color", {"color": TeamColor.UNKNOWN}),
        ("chip_angle", {"firmware": FirmwareConfig(chip_angle=0.3)}),
    ],
)
def test_a_bad_transceiver_setting_names_its_key(key: str, kwargs: dict[str, object]) -> None:
    options: dict[str, object] = {"color": BLUE, **kwargs}
    with pytest.raises(ConfigError, match=key):
        Transceiver(field(1), endpoint="memory", **options)  # type: ignore[arg-type]


def _split_as_before(buffer: bytearray, data: bytes) -> list[bytes]:
    """``_SerialSplitter.feed`` as it was before its one-unit shortcut (the general loop alone)."""
    buffer += data
    units: list[bytes] = []
    start = 0
    while (end := buffer.find(0, start)) >= 0:
        units.append(bytes(buffer[start : end + 1]))
        start = end + 1
    del buffer[:start]
    if len(buffer) > 2 * MAX_WIRE:
        units.append(bytes(buffer))
        buffer.clear()
    return units


@given(
    st.lists(
        st.one_of(
            st.binary(max_size=40),
            st.binary(max_size=20).map(lambda b: b.replace(b"\x00", b"\x01") + b"\x00"),  # one whole unit
            st.binary(min_size=300, max_size=700),
        ),
        max_size=12,
    )
)
def test_the_splitter_cuts_any_reads_into_the_units_it_always_cut(reads: list[bytes]) -> None:
    splitter, buffer = _SerialSplitter(), bytearray()
    for data in reads:
        assert splitter.feed(data) == _split_as_before(buffer, data)
