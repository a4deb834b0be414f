"""The radio transport is configuration: a pair:// cable, a real pty and python-can's virtual bus play the same
match for the same seed, and each tick's frame reaches its base station in that tick on all three."""

from __future__ import annotations

import json
import os
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass

import can.interfaces.virtual
import pytest
import serial

from firmware_proto import RadioFrame, RobotCommand, frames
from robostack.cli import main
from robostack.errors import ConfigError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.radio import RadioLink
from robostack.radio.pair import cable_names
from sim.endpoints import open_endpoint
from sim.runner import MATCHES, RADIOS, InProcessMatch, MatchOptions, MatchResult
from sim.transceiver import Transceiver
from sim.truth import Truth
from sim.world import SimWorld

SECONDS = 6.0
SEED = 3


def pty_fds() -> int:
    """Open file descriptors of this process on a pty (master or slave)."""
    count = 0
    for fd in os.listdir("/proc/self/fd"):
        try:
            target = os.readlink(f"/proc/self/fd/{fd}")
        except OSError:
            continue
        count += target.startswith(("/dev/pts/", "/dev/ptmx"))
    return count


@dataclass(frozen=True)
class Played:
    result: MatchResult
    truth: Truth
    arrived: dict[TeamColor, tuple[int, int]]  # (frames the link sent, frames its station read)
    telemetry: dict[TeamColor, tuple[int, int]]  # (telemetry the station sent, telemetry the link heard)


def opened() -> tuple[set[str], int, set[object]]:
    return set(cable_names()), pty_fds(), set(can.interfaces.virtual.channels)


def assert_released(before: tuple[set[str], int, set[object]]) -> None:
    """Every link, pair:// cable, pty and virtual CAN channel opened since ``before`` is closed."""
    cables, ptys, channels = before
    leaked = RadioLink.open_links()
    for link in leaked:
        link.close()
    assert not leaked, f"links left open: {leaked}"
    assert set(cable_names()) <= cables, "a pair:// end left open"
    assert pty_fds() <= ptys, "a pty left open"
    assert set(can.interfaces.virtual.channels) <= channels, "a virtual CAN bus left open"


@pytest.fixture(autouse=True)
def releases_everything() -> Iterator[None]:
    before = opened()
    yield
    assert_released(before)


def play(radio: str, seconds: float = SECONDS, seed: int = SEED) -> Played:
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=seconds, seed=seed), radio=radio) as match:
        result = match.run()
        arrived, telemetry = {}, {}
        for color, link in match.links.items():
            station = match.field.stations[color]
            arrived[color] = (link.frames_sent, station.frames_arrived)
            telemetry[color] = (station.telemetry_sent, link.stats().telemetry_received)
        return Played(result, match.world.truth(), arrived, telemetry)


@pytest.fixture(scope="module")
def played() -> dict[str, Played]:
    before = opened()
    runs = {radio: play(radio) for radio in RADIOS}
    assert_released(before)
    return runs


@pytest.mark.parametrize("radio", list(RADIOS))
def test_every_frame_and_every_telemetry_crosses_every_transport_in_its_tick(
    played: dict[str, Played], radio: str
) -> None:
    run = played[radio]
    assert run.result.radio == {"frames": 2 * 100 * SECONDS, "errors": 0}
    for color in TeamColor.YELLOW, TeamColor.BLUE:
        sent, arrived = run.arrived[color]
        assert sent == arrived == 100 * SECONDS
        sent, heard = run.telemetry[color]
        assert sent == heard == 50 * SECONDS * 2  # 50 Hz, two robots


def test_the_same_seed_plays_the_same_match_on_every_transport(played: dict[str, Played]) -> None:
    pair = played["pair"]
    for radio in ("pty", "can"):
        assert played[radio].result == pair.result, radio
        assert played[radio].truth == pair.truth, radio


def test_two_matches_on_virtual_can_in_one_process_never_cross_talk() -> None:
    alone = play("can", seconds=2.0, seed=8)
    options = MatchOptions(MATCHES["2v2"], duration_s=2.0, seed=8)
    with InProcessMatch(options, radio="can") as one, InProcessMatch(options, radio="can") as two:
        urls = {station.stack_url for match in (one, two) for station in match.field.stations.values()}
        assert len(urls) == 4
        for _ in range(200):
            one.step()
            two.step()
        assert one.result() == two.result() == alone.result
        assert one.world.truth() == two.world.truth() == alone.truth


@pytest.mark.parametrize("radio", ["pty", "can"])
def test_robostack_sim_takes_the_radio_by_configuration(
    radio: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sim", "--match", "2v2", "--duration", "2", "--seed", "4", "--radio", radio, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["radio"] == {"frames": 400, "errors": 0}


def test_an_unknown_radio_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ConfigError, match="radio"):
        InProcessMatch(MatchOptions(MATCHES["2v2"]), radio="loop")
    with pytest.raises(SystemExit) as stop:
        main(["sim", "--radio", "loop"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "--radio" in err and err.count("\n") == 1


def test_a_fresh_can_endpoint_gets_a_channel_of_its_own() -> None:
    a, b = open_endpoint("can"), open_endpoint("can")
    try:
        assert a.stack_url.startswith("can://virtual/") and a.stack_url != b.stack_url
    finally:
        a.close()
        b.close()


def test_the_base_station_waits_for_a_frame_the_pty_delivers_in_pieces() -> None:
    """A pty may hand bytes over late and in pieces: ``await_frames`` reads until the frame is whole."""
    world = SimWorld(FieldGeometry.division_b())
    world.add_robot(TeamColor.BLUE, 3, 0.0, 0.0, 0.0)
    with Transceiver(world, TeamColor.BLUE, endpoint="pty") as station:
        port = serial.Serial(station.stack_url, timeout=0, write_timeout=1.0)
        try:
            wire = frames.encode(RadioFrame(7, (RobotCommand(3, vx=1.0),)))
            port.write(wire[:5])
            assert not station.await_frames(1, timeout=0.05)  # half a frame is not a frame
            writer = threading.Timer(0.05, port.write, args=(wire[5:],))
            writer.start()
            started = time.monotonic()
            assert station.await_frames(1, timeout=2.0)
            assert time.monotonic() - started < 1.0
            writer.join()
            station.tick(0.0)
            assert station.last_seq == 7 and station.stats.frames_received == 1
        finally:
            port.close()


def test_a_hand_off_that_never_completes_is_counted_not_waited_for(monkeypatch: pytest.MonkeyPatch) -> None:
    # Only blue's hand-over fails. (A shortened HANDOFF_TIMEOUT for every transport made this flaky on a loaded
    # machine: yellow's real pty could then be late too, and count a second error.)
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=1.0), radio="pty") as match:
        station = match.field.stations[TeamColor.BLUE]
        monkeypatch.setattr(station, "await_frames", lambda count, timeout: False)
        match.step()
        assert match.result().radio["errors"] == 1


@pytest.mark.slow
def test_a_full_match_is_the_same_on_every_transport() -> None:
    runs = {radio: play(radio, seconds=60.0, seed=1) for radio in RADIOS}
    assert runs["pair"].result.score["yellow"] + runs["pair"].result.score["blue"] > 0  # something happened
    for radio in ("pty", "can"):
        assert runs[radio].result == runs["pair"].result and runs[radio].truth == runs["pair"].truth
