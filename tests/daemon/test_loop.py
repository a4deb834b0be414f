"""The field daemon's loop on a fake clock, scripted sockets and an in-process ``pair://`` link: when it ticks,
what the robots get when vision goes silent or the referee says HALT, the close, and a link that fails."""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import pytest
from mcap.reader import make_reader

from firmware_proto import RadioFrame, StreamDecoder
from robostack.daemon import Daemon, DaemonTiming, LinkKeeper
from robostack.model.health import AlertKind
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig, TeamPipeline
from robostack.radio import LinkError, RadioLink, open_link
from robostack.recording import Recorder, schemas
from robostack.recording.live import LiveView
from robostack.referee.messages import RefereeCommand
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.baseline import BaselineTeam
from tests.daemon.conftest import fail_port
from tests.radio.conftest import FakeClock
from tests.recording.foxglove_ws import Viewer
from tests.recording.jsonshape import violations
from tests.soccer.test_pipeline import camera, referee

ROBOTS = (0, 1)
_names = itertools.count()


class Clock(FakeClock):
    """The radio tests' fake clock (from 100 s), in whole ns as the daemon's real one; the fake ``wait`` moves it."""

    def set(self, t: float) -> None:
        """To ``t`` or the next whole ns after it (never before: a deadline must be reached)."""
        ns = round(t * 1e9)
        self.now = ns / 1e9 if ns / 1e9 >= t else (ns + 1) / 1e9


class Scripted:
    """A socket whose datagrams arrive at scripted times; ``poll`` stamps them with the clock, as the kernel's
    queue and ``UdpReceiver`` do."""

    def __init__(self, clock: Clock, schedule: Sequence[tuple[float, bytes]]) -> None:
        self.clock = clock
        self.schedule = sorted(schedule, key=lambda item: item[0])
        self.closed = False

    def next_arrival(self) -> float:
        return self.schedule[0][0] if self.schedule else math.inf

    def poll(self, max_datagrams: int = 256) -> list[tuple[float, bytes]]:
        due = [data for t, data in self.schedule if t <= self.clock.now][:max_datagrams]
        del self.schedule[: len(due)]
        return [(self.clock.now, data) for data in due]

    def fileno(self) -> int:
        return -1

    def close(self) -> None:
        self.closed = True


class Field:
    """The fake world around one daemon: the clock, the two sockets, and ``wait``, which moves the clock to the
    next arrival or the timeout. ``at`` runs an action (a signal, a link failure) once its time has come."""

    def __init__(self, vision: Sequence[tuple[float, bytes]], referee: Sequence[tuple[float, bytes]]) -> None:
        self.clock = Clock()
        self.vision = Scripted(self.clock, [(100.0 + t, d) for t, d in vision])
        self.referee = Scripted(self.clock, [(100.0 + t, d) for t, d in referee])
        self.actions: list[tuple[float, Callable[[], None]]] = []
        self.waits: list[float] = []

    def at(self, t: float, action: Callable[[], None]) -> None:
        self.actions.append((100.0 + t, action))

    def wait(self, descriptors: Sequence[int], timeout: float) -> None:
        self.waits.append(timeout)
        assert len(self.waits) < 100_000, "the loop does not get on"
        target = min(self.clock.now + timeout, self.vision.next_arrival(), self.referee.next_arrival())
        self.clock.set(max(self.clock.now, target))
        for item in [item for item in self.actions if item[0] <= self.clock.now]:
            self.actions.remove(item)
            item[1]()


def frames_at(vision_hz: float, until: float, cameras: int = 1) -> list[tuple[float, bytes]]:
    """Camera frames from t = 0 to ``until`` at ``vision_hz``; ``cameras`` datagrams (the same scene) per frame."""
    return [
        (k / vision_hz, camera(k)) for k in range(math.floor(until * vision_hz) + 1) for _ in range(cameras)
    ]


def referee_at(
    command: RefereeCommand, until: float, *, halt_at: float | None = None
) -> list[tuple[float, bytes]]:
    out = []
    for k in range(math.floor(until * 10) + 1):
        t = k / 10
        halted = halt_at is not None and t >= halt_at
        out.append((t, referee(RefereeCommand.HALT if halted else command, 2 if halted else 1, t)))
    return out


class Base:
    """The other end of the daemon's ``pair://`` cable: every frame the daemon sent, with the clock's time."""

    def __init__(self, clock: Clock) -> None:
        self.url = f"pair://daemon-test-{next(_names)}"
        self.clock = clock
        self.sent: list[tuple[float, RadioFrame]] = []
        self._decoder = StreamDecoder()
        self.opened: list[float] = []
        self.refuse = 0  # opens that fail before one succeeds

    def open(self, url: str) -> RadioLink:
        self.opened.append(self.clock.now)
        if self.refuse:
            self.refuse -= 1
            raise LinkError(f"{url}: cannot open: no base station (test)")
        return open_link(url, clock=self.clock, stop_robots=ROBOTS)

    def tap(self, direction: str, data: bytes) -> None:
        if direction == "tx":
            for frame in self._decoder.feed(data):
                assert isinstance(frame, RadioFrame)
                self.sent.append((self.clock.now, frame))


def daemon(
    field: Field,
    *,
    base: Base | None = None,
    recorder: Recorder | None = None,
    live: LiveView | None = None,
    **timing: float,
) -> tuple[Daemon, Base]:
    base = base or Base(field.clock)
    config = PipelineConfig(
        GameStateConfig(our_color=TeamColor.YELLOW), geometry=FieldGeometry.division_b(), robot_ids=ROBOTS
    )
    keeper = LinkKeeper(base.url, base.open, clock=field.clock)
    keeper.tap = base.tap
    built = Daemon(
        TeamPipeline(config, BaselineTeam()),
        field.vision,
        field.referee,
        keeper,
        clock=field.clock,
        wait=field.wait,
        timing=DaemonTiming(**timing),
        recorder=recorder,
        live=live,
    )
    return built, base


@pytest.fixture
def closing() -> Iterator[list[Daemon]]:
    made: list[Daemon] = []
    yield made
    for each in made:
        each.close()


def stopped(frame: RadioFrame) -> bool:
    return all(c.stop or c.vx == c.vy == c.omega == 0 for c in frame.commands)


def test_one_tick_per_camera_frame_and_the_cameras_of_one_frame_merge(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 1.0, cameras=2), referee_at(RefereeCommand.FORCE_START, 1.0))
    run, base = daemon(field)
    closing.append(run)
    run.run(duration=1.0)
    status = run.report(field.clock())
    assert status.vision_ticks == 61 and status.fallback_ticks == 0  # 61 frames of 2 datagrams each
    assert status.datagrams == {"vision": 122, "referee": 11}
    assert len(base.sent) == 61 and not all(stopped(frame) for _, frame in base.sent[5:])  # it plays
    assert status.latency_samples == 61 and status.latency_p99_s == 0.0  # the fake clock stands during a tick


def test_a_fast_camera_is_held_to_the_minimum_tick_interval(closing: list[Daemon]) -> None:
    field = Field(frames_at(400, 0.5), referee_at(RefereeCommand.FORCE_START, 0.5))
    run, base = daemon(field, min_tick_interval=0.005)
    closing.append(run)
    run.run(duration=0.5)
    times = [t for t, _ in base.sent]
    assert min(b - a for a, b in itertools.pairwise(times)) >= 0.005 - 1e-9
    assert 95 <= len(times) <= 101  # 200 Hz, not 400


def test_silent_vision_ticks_at_the_fallback_rate_and_stops_within_one_tick(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 0.5), referee_at(RefereeCommand.FORCE_START, 1.5))
    run, base = daemon(field, fallback_interval=0.02)
    closing.append(run)
    run.run(duration=1.5)
    last_frame = 100.0 + 30 / 60
    stale = last_frame + run.pipeline.config.safety.stale_vision_s
    after = [(t, frame) for t, frame in base.sent if t > last_frame]
    gaps = [b[0] - a[0] for a, b in itertools.pairwise(after)]
    assert gaps and max(gaps) == pytest.approx(0.02, abs=1e-6)  # the fallback, nothing slower
    assert not all(stopped(frame) for t, frame in base.sent if t <= last_frame)
    assert all(stopped(frame) for t, frame in after if t > stale + 0.02)  # at most one fallback tick late
    assert any(kind is AlertKind.VISION_STALE for kind, _ in run.pipeline.active_alerts)
    assert all(wait <= 0.02 + 1e-9 for wait in field.waits)  # never a wait past the next tick


def test_halt_stops_every_robot_at_the_next_tick(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 1.0), referee_at(RefereeCommand.FORCE_START, 1.0, halt_at=0.5))
    run, base = daemon(field)
    closing.append(run)
    run.run(duration=1.0)
    before = [frame for t, frame in base.sent if t < 100.5]
    after = [frame for t, frame in base.sent if t >= 100.5]
    assert not all(stopped(frame) for frame in before[10:])
    assert after and all(
        stopped(frame) and {c.robot_id for c in frame.commands} == set(ROBOTS) for frame in after
    )


def test_stop_leaves_the_loop_and_close_sends_the_stop_frames(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 2.0), referee_at(RefereeCommand.FORCE_START, 2.0))
    run, base = daemon(field)
    field.at(0.4, run.stop)  # what the CLI's SIGTERM handler does
    run.run()
    assert run.stopping and field.clock() == pytest.approx(100.4, abs=0.02)
    link = run.pipeline.link
    run.close()
    assert link is not None and link.closed and field.vision.closed and field.referee.closed
    last = [frame for _, frame in base.sent[-3:]]
    assert all(all(c.stop for c in frame.commands) for frame in last)
    assert [sorted(c.robot_id for c in frame.commands) for frame in last] == [list(ROBOTS)] * 3
    run.close()  # safe twice


def test_a_link_that_cannot_open_is_retried_with_back_off_while_the_loop_ticks(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 3.0), referee_at(RefereeCommand.FORCE_START, 3.0))
    base = Base(field.clock)
    base.refuse = 4
    run, _ = daemon(field, base=base)
    closing.append(run)
    run.run(duration=3.0)
    tries = [t - 100.0 for t in base.opened]
    assert tries == pytest.approx([0.0, 0.25, 0.75, 1.75, 3.75][: len(tries)], abs=0.02)
    assert len(tries) == 4 and run.radio.link is None and run.radio.failures == 4
    assert run.ticks >= 180  # the loop went on: it decided every frame, the frames went nowhere
    assert run.pipeline.link_state.value == "lost"


def test_a_port_that_fails_is_closed_and_reopened_and_the_pipeline_sends_on_the_new_link(
    closing: list[Daemon],
) -> None:
    field = Field(frames_at(60, 2.0), referee_at(RefereeCommand.FORCE_START, 2.0))
    run, base = daemon(field)
    closing.append(run)
    first = run.radio.link
    assert first is not None
    field.at(0.5, lambda: fail_port(first))
    run.run(duration=2.0)
    second = run.radio.link
    assert second is not None and second is not first and run.pipeline.link is second
    assert first.closed and run.radio.failures == 1 and run.radio.opened == 2
    assert base.opened[1] - base.opened[0] == pytest.approx(0.5 + 0.25, abs=0.03)
    assert [t for t, _ in base.sent if 100.52 < t < 100.74] == []  # down: nothing went out
    assert any(t > 100.76 for t, _ in base.sent)  # and then the robots heard us again


def test_writes_that_keep_failing_make_the_port_failed(closing: list[Daemon]) -> None:
    field = Field(frames_at(60, 1.0), referee_at(RefereeCommand.FORCE_START, 1.0))
    run, _ = daemon(field)
    closing.append(run)
    first = run.radio.link
    assert first is not None

    def broken(encoded: object) -> None:
        raise OSError(5, "Input/output error (test)")

    field.at(0.3, lambda: setattr(first, "_write", broken))
    run.run(duration=1.0)
    assert run.radio.failures == 1 and run.radio.link is not first and first.closed


def recorded(
    path: Path,
    seconds: float,
    *,
    halt_at: float | None = None,
    fail_at: Sequence[float] = (),
    refuse: int = 0,
) -> Daemon:
    """A daemon run for ``seconds`` on two cameras at 60 Hz and a FORCE_START (HALT at ``halt_at``), recorded to
    ``path``; its port fails at each of ``fail_at`` (reopened 0.25 s later), its first ``refuse`` opens fail;
    closed, so the file is finished."""
    field = Field(
        frames_at(60, seconds, cameras=2), referee_at(RefereeCommand.FORCE_START, seconds, halt_at=halt_at)
    )
    base = Base(field.clock)
    base.refuse = refuse
    run, _ = daemon(field, base=base, recorder=Recorder(str(path), clock=field.clock))
    for t in fail_at:
        field.at(t, lambda: fail_port(run.radio.link))
    try:
        run.run(duration=seconds)
    finally:
        run.close()
    return run


def test_the_daemon_recording_replays_identically(tmp_path: Path) -> None:
    from robostack.replay import read_log, replay_team

    path = tmp_path / "daemon.mcap"
    run = recorded(path, 1.5, halt_at=1.0)
    with path.open("rb") as stream:
        diagnostics = [
            json.loads(m.data) for _, _, m in make_reader(stream).iter_messages(topics=["/diagnostics"])
        ]
    assert all(violations(d, schemas.DIAGNOSTICS_SCHEMA) == [] for d in diagnostics)
    assert 60 < sum(d["latency"]["samples"] for d in diagnostics) <= run.ticks  # the vision ticks
    log = read_log(str(path))
    assert log.finished and [team.prefix for team in log.teams] == [""]
    result = replay_team(log.teams[0], log.source, finished=log.finished)
    assert result.ticks == run.ticks and result.identical == result.ticks and result.close == "identical"


def test_the_live_view_gets_the_recordings_messages_while_the_daemon_runs(tmp_path: Path) -> None:
    field = Field(frames_at(60, 0.5), referee_at(RefereeCommand.FORCE_START, 0.5))
    path = tmp_path / "daemon.mcap"
    live = LiveView.start(0)
    run, _ = daemon(
        field, recorder=Recorder(str(path), clock=field.clock), live=live
    )  # advertises the channels
    seen: list[tuple[int, int, bytes]] = []
    try:
        with Viewer(live.port) as viewer:
            _, advertised = viewer.channels({schemas.DECISIONS, schemas.SCENE})
            viewer.subscribe({1: advertised[schemas.DECISIONS]["id"]})
            deadline = time.monotonic() + 5.0
            while not any(channel.has_sinks() for channel in live._channels):  # the subscription arrived
                assert time.monotonic() < deadline, "the subscription never arrived"
                time.sleep(0.01)
            run.run(duration=0.5)
            # read while the server still runs: stopping it may cut what it has not written to the socket yet
            with contextlib.suppress(TimeoutError, ConnectionError):
                while len(seen) < run.ticks:
                    seen.append(viewer.message(time.monotonic() + 5.0))
    finally:
        run.close()
    with path.open("rb") as stream:
        recorded = [
            (m.log_time, m.data) for _, _, m in make_reader(stream).iter_messages(topics=["/decisions"])
        ]
    assert run.ticks > 20 and len(recorded) == run.ticks
    assert [(log_time, data) for _, log_time, data in seen] == recorded  # the file's messages, as recorded


def link_changes(path: Path) -> list[tuple[float, dict[str, str]]]:
    with path.open("rb") as stream:
        return [
            (m.log_time / 1e9 - 100.0, json.loads(m.data))
            for _, _, m in make_reader(stream).iter_messages(topics=[schemas.RADIO_LINK])
        ]


@pytest.mark.parametrize(
    ("fail_at", "refuse", "seconds", "states"),
    [
        ((0.5,), 0, 1.5, "open down open"),  # failed, reopened 0.25 s later: the close's stop frames go out
        ((0.3, 0.7), 0, 1.5, "open down open down open"),  # twice (the back-off doubled: up again at 1.2 s)
        ((0.4,), 1, 1.5, "down open down open"),  # down from the start, up at 0.25 s, failed and reopened
        ((1.3,), 0, 1.45, "open down"),  # down at the end: no stop frame went out, none is replayed
    ],
)
def test_a_recording_across_a_link_failure_replays_identically(
    tmp_path: Path, fail_at: tuple[float, ...], refuse: int, seconds: float, states: str
) -> None:
    """The link's changes are recorded (``/radio/link``) and the replay makes them: while the link is down the
    replayed pipeline sends nothing either, and a reopened link's sequence numbers start from 0 again."""
    from robostack.replay import read_log, replay_team

    path = tmp_path / "failed.mcap"
    run = recorded(path, seconds, halt_at=1.0, fail_at=fail_at, refuse=refuse)
    up_at_end = states.endswith("open")
    assert run.radio.failures == len(fail_at) + refuse and run.stops_sent is up_at_end
    changes = link_changes(path)
    assert all(violations(change, schemas.LINK_SCHEMA) == [] for _, change in changes)
    assert [change["state"] for _, change in changes] == states.split()
    assert changes[0][0] == 0.0  # the first try, at the start
    assert all(change["detail"].endswith("; reopening") for _, change in changes if change["state"] == "down")
    log = read_log(str(path))
    result = replay_team(log.teams[0], log.source, finished=log.finished)
    assert result.ticks == run.ticks and result.identical == result.ticks, result.first
    assert result.close == "identical"

    # Without the link's changes (a recording from before /radio/link) the replay differs where it used to.
    team = log.teams[0]
    team.events[:] = [event for event in team.events if event.topic != schemas.RADIO_LINK]
    old = replay_team(team, log.source, finished=log.finished)
    assert old.first is not None and old.identical < old.ticks
    assert old.close == ("different" if up_at_end else "not recorded")


def test_replay_check_says_identical_across_a_failure_and_names_a_damaged_link_change(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from tests.replay.conftest import run as replay
    from tests.replay.test_replay import rewrite

    path = tmp_path / "failed.mcap"
    run = recorded(path, 1.0, fail_at=(0.5,))
    code, out, err = replay(capsys, str(path), "--check")
    assert code == 0 and f"team: identical {run.ticks}/{run.ticks} ticks, close identical" in out, out + err

    def damaged(topic: str, index: int, data: bytes) -> bytes | None:
        return data.replace(b'"down"', b'"up"') if topic == schemas.RADIO_LINK else data

    bad = rewrite(path, tmp_path / "bad.mcap", damaged)
    code, out, err = replay(capsys, str(bad), "--check")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert "/radio/link at " in err and "expected a link change {link, state: open or down, detail}" in err


def test_a_link_that_refuses_a_frame_mid_tick_fails_and_the_recording_still_replays_identically(
    tmp_path: Path,
) -> None:
    """The link raises LinkError from ``send`` (closed under the tick): the daemon fails the port, and the
    pipeline, which has decided that tick, recorded it before the error went on, so the replay is the run."""
    from robostack.replay import read_log, replay_team

    path = tmp_path / "daemon.mcap"
    field = Field(frames_at(60, 1.5, cameras=2), referee_at(RefereeCommand.FORCE_START, 1.5))
    run, _ = daemon(field, recorder=Recorder(str(path), clock=field.clock))
    refused: list[float] = []

    def refuse() -> None:
        link = run.radio.link
        assert link is not None

        def send(*args: object, **kwargs: object) -> int:
            refused.append(field.clock.now)
            raise LinkError(f"{link.url}: the link is closed (test)")

        link.send = send  # type: ignore[method-assign]

    field.at(0.5, refuse)
    try:
        run.run(duration=1.5)
    finally:
        run.close()
    assert len(refused) == 1 and run.radio.failures == 1 and run.radio.opened == 2
    changes = link_changes(path)
    assert [change["state"] for _, change in changes] == ["open", "down", "open"]
    assert changes[1][0] == pytest.approx(refused[0] - 100.0, abs=1e-6)  # down at the refused tick
    assert changes[1][1]["detail"].endswith("the link is closed (test)")
    log = read_log(str(path))
    result = replay_team(log.teams[0], log.source, finished=log.finished)
    assert result.ticks == run.ticks and result.identical == result.ticks and result.close == "identical"
