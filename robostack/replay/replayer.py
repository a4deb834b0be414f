"""Re-run a recorded team on its recorded inputs and recorded clock, and compare every radio frame it sends.

Per team of a recording (:mod:`.log`): a fresh ``TeamPipeline`` of the recorded configuration and team
(:mod:`.config`) with a :class:`~robostack.replay.link.ReplayLink`, then every message in file order, at its
recorded time:

- ``/vision/wrapper``, ``/referee``: handed to the pipeline, as the stack received them;
- ``/radio/rx``: handed to the link, which decodes it at the next ``recv`` (the link's health follows);
- ``/radio/link``: the recorded pipeline went on with another link (the field daemon's port failed, or was
  opened): ``down``, the replayed pipeline goes on with none (it decides, its frames go nowhere, as the
  recorded ones did); ``open``, with a new :class:`~robostack.replay.link.ReplayLink` (its sequence numbers
  from 0, as a reopened port's). A recording from before this channel has none: one link throughout;
- ``/radio/tx``: kept as the recorded frames of the next tick (a tick's frames are written before its
  ``/world`` and ``/decisions``, in the same call);
- the tick mark (``/world``, or ``/decisions``): ``tick(t)`` at the mark's exact ``t``; the frames the link
  sent in it are compared with the recorded ones.

After the last tick the pipeline is closed and the link's stop frames are compared with the frames recorded
after the last tick — when the recording has any (a killed recording has none, and then the close is not
compared), or when the recorded link was down at the end (no stop frame could go out, none is recorded, and
the replayed pipeline, on no link, sends none either).

The recorded clock: a tick's time is its mark's JSON ``t`` (full precision). A datagram's is its log time
(ns); when that log time is a tick's too, the tick's exact ``t`` is used (the in-process match hands the
datagrams over at the float time the next tick then runs at, which ns do not always round-trip), otherwise
ns / 10⁹. Nothing reads the wall clock; the caller times the replay if it wants its speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from robostack.errors import ConfigError
from robostack.pipeline import PipelineConfig, TeamPipeline, Tick
from robostack.radio.link import ALL_ROBOTS
from robostack.recording import schemas
from robostack.recording.recorder import MessageSink
from robostack.recording.team import TeamRecorder
from robostack.replay import config as recorded
from robostack.replay.compare import first_difference
from robostack.replay.link import ReplayLink
from robostack.replay.log import Event, RecordingLog, TeamLog, team_name
from robostack.soccer.team import Team

Progress = Callable[[int], object]
"""Told of the ticks run since it was last told (a progress bar's ``update``), every :data:`PROGRESS_EVERY`."""
PROGRESS_EVERY = 100


@dataclass(frozen=True)
class Difference:
    """The first tick (or the close) whose frames differ: when, and what (:func:`.compare.first_difference`)."""

    t: float
    what: str
    tick: int | None  # 1-based; None: the close


@dataclass(frozen=True)
class TeamReplay:
    """One team's replay: ``identical`` of ``ticks`` ticks sent the recorded frames; the close's stop frames
    were ``close`` (``"identical"``, ``"different"``, ``"not recorded"`` or not compared); the first difference,
    if any; ``start_s``, ``end_s``: the first and the last tick run (compared or not), on the recorded clock."""

    prefix: str
    ticks: int
    identical: int
    close: str
    first: Difference | None
    start_s: float
    end_s: float

    @property
    def ok(self) -> bool:
        return self.identical == self.ticks and self.close != "different"

    @property
    def team(self) -> str:
        return team_name(self.prefix)


class _Clock:
    """The recorded clock: set to each message's time before it is handed over."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def replay_team(
    team: TeamLog,
    source: str,
    *,
    from_s: float = 0.0,
    to_s: float = math.inf,
    finished: bool = True,
    progress: Progress | None = None,
) -> TeamReplay:
    """Replay one team of the recording ``source`` (see the module docstring).

    Only the ticks from ``from_s`` to ``to_s`` seconds after the team's first tick are compared and counted;
    the ticks before ``from_s`` run all the same (the tracker and the game state need their history), the
    replay stops after ``to_s``, and then the close is not compared. Nor is it in a file that was not
    ``finished``: what it holds after the last tick may be the start of a tick the cut took the rest of.
    """
    replayer = Replayer(team, source, from_s)
    replayer.run(team, to_s=to_s, finished=finished, progress=progress)
    return replayer.result()


class Replayer:
    """One team's pipeline on the recording, and the tally of its ticks.

    ``policy`` and ``config`` replace the recorded team and configuration (a what-if, a converted log);
    with a ``recorder`` the replayed pipeline is recorded into it under the team's prefix, ``/config``
    describing the team it plays (:class:`~robostack.recording.team.TeamRecorder`). Subclasses see each
    recorded ``/decisions`` message after its tick (:meth:`decided`).
    """

    def __init__(
        self,
        team: TeamLog,
        source: str,
        from_s: float = 0.0,
        *,
        policy: Team | None = None,
        config: PipelineConfig | None = None,
        recorder: MessageSink | None = None,
    ) -> None:
        document = team.config or {}
        where = config_where(team, source)
        config = recorded.pipeline_config(document, where) if config is None else config
        policy = recorded.team(document, where) if policy is None else policy
        mark = _mark(team, source)
        self.prefix = team.prefix
        self.source = source
        self.mark = mark
        self.exact = {event.log_time: event.t for event in team.events if event.topic == mark}
        first = next((event for event in team.events if event.topic == mark), None)
        self.first_tick = 0.0 if first is None else self._time(first)
        self.from_s = from_s
        self.clock = _Clock()
        self._stop_robots = config.robot_ids or ALL_ROBOTS
        self.link_url = team.link_url
        self.link: ReplayLink | None = self._new_link()
        self.sent: list[bytes] = []
        self.pipeline = TeamPipeline(config, policy, self.link)
        self._recorded_tap = None
        if recorder is not None:
            # /config at the recording's first time, not at 0 (a converted log's times are Unix times); the
            # pipeline and its link are made already, and the first message sets the clock again
            self.clock.now = self._time(team.events[0]) if team.events else 0.0
            TeamRecorder(recorder, self.pipeline, clock=self.clock, prefix=team.prefix).attach()
            self._recorded_tap = self.link.tap
        self.link.tap = self._tapped
        self.pending: list[bytes] = []  # recorded frames since the last tick
        self.ticks = self.identical = self.run_ticks = 0
        self.first: Difference | None = None
        self.start: float | None = None
        self.end = 0.0
        self.close_state = "not recorded"
        self.last: Tick | None = None  # the latest tick run
        self.counted = False  # whether it is in the --from/--to window

    def run(
        self,
        team: TeamLog,
        *,
        to_s: float = math.inf,
        finished: bool = True,
        progress: Progress | None = None,
    ) -> None:
        """Every message of ``team`` up to ``to_s`` s after its first tick, then the close."""
        told = 0
        try:
            for event in team.events:
                if event.topic == self.mark and self.since_first(event) > to_s:
                    self.close_state = "not compared (--to)"
                    self.pending = []
                    break
                self.handle(event)
                if progress is not None and self.run_ticks - told >= PROGRESS_EVERY:
                    progress(self.run_ticks - told)
                    told = self.run_ticks
            else:
                if not finished:
                    self.close_state = "not recorded (file not finished)"
                    self.pending = []
        finally:
            self.close()
            if progress is not None and self.run_ticks > told:
                progress(self.run_ticks - told)

    def _tapped(self, direction: str, data: bytes) -> None:
        if direction == "tx":
            self.sent.append(data)
        if self._recorded_tap is not None:
            self._recorded_tap(direction, data)

    def since_first(self, event: Event) -> float:
        """Seconds from the team's first tick to ``event``."""
        return self._time(event) - self.first_tick

    def _time(self, event: Event) -> float:
        if event.topic == self.mark and event.t is not None:
            return event.t
        exact = self.exact.get(event.log_time)
        return exact if exact is not None else event.log_time / 1e9

    def handle(self, event: Event) -> None:
        """One recorded message, at its recorded time (the module docstring says what each topic does)."""
        self.clock.now = now = self._time(event)
        topic = event.topic
        if topic == schemas.VISION:
            self.pipeline.vision(event.data, now)
        elif topic == schemas.REFEREE:
            self.pipeline.referee(event.data, now)
        elif topic == schemas.RADIO_RX:
            if self.link is not None:  # (a recording has no telemetry while its link is down)
                self.link.hear(event.data)
                self.link.drain()
        elif topic == schemas.RADIO_LINK:
            self._relink(event, now)
        elif topic == schemas.RADIO_TX:
            self.pending.append(event.data)
        elif topic == self.mark:
            self._tick(now)
        if topic == schemas.DECISIONS and self.counted:
            self.decided(event)

    def _new_link(self) -> ReplayLink:
        """A link as the recorded team's: its URL, the replay's clock, stop frames to the team's robots."""
        return ReplayLink(self.link_url, clock=self.clock, stop_robots=self._stop_robots)

    def _relink(self, event: Event, now: float) -> None:
        """The recorded pipeline's link changed (``/radio/link``): the replayed one's does the same."""
        old, self.link = self.link, None
        if old is not None:  # its close's stop frames are no frames of the recording (the daemon's neither)
            old.tap = None
            old.close()
        if event.data == schemas.LINK_OPEN.encode():
            self.link = self._new_link()
            self.link.tap = self._tapped
        self.pipeline.replace_link(self.link, now, event.detail)

    def decided(self, event: Event) -> None:
        """A recorded ``/decisions`` message, after the tick it belongs to (:attr:`last`) ran; in the
        window only."""

    def ticked(self) -> None:
        """After each tick in the window (:attr:`last`)."""

    def _tick(self, now: float) -> None:
        self.sent.clear()
        self.last = self.pipeline.tick(now)
        self.run_ticks += 1
        recorded_frames, self.pending = self.pending, []
        self.start = now if self.start is None else self.start
        self.end = now
        self.counted = now - self.first_tick >= self.from_s
        if not self.counted:  # run, not compared (--from)
            return
        self.ticks += 1
        self.ticked()
        what = first_difference(recorded_frames, self.sent)
        if what is None:
            self.identical += 1
        elif self.first is None:
            self.first = Difference(now, what, self.ticks)

    def close(self) -> None:
        """Close the pipeline (its link sends the stop frames) and compare them with the recorded close."""
        self.sent.clear()
        self.pipeline.close()
        down = self.pipeline.link is None and self.close_state == "not recorded"  # down at the end, recorded
        if not self.pending and not down:
            return
        what = first_difference(self.pending, self.sent)
        self.close_state = "identical" if what is None else "different"
        if what is not None and self.first is None:
            self.first = Difference(self.clock.now, what, None)

    def result(self) -> TeamReplay:
        start = self.start if self.start is not None else 0.0
        return TeamReplay(
            self.prefix, self.ticks, self.identical, self.close_state, self.first, start, self.end
        )


def check_team(team: TeamLog, source: str, *, rebuild: bool = True) -> None:
    """The ``ConfigError`` a :class:`Replayer` of ``team`` would raise at its start, without running it: its
    recorded ``/config``, the team it rebuilds from it (with ``rebuild``; a what-if brings its own) and its tick
    marks. The caller checks every team here first, so that no team replays before a bad one is found."""
    document = team.config or {}
    recorded.pipeline_config(document, config_where(team, source))
    if rebuild:
        recorded.team(document, config_where(team, source))
    _mark(team, source)


def tick_times(team: TeamLog) -> list[float]:
    """The times of ``team``'s ticks on the recorded clock (s), in file order."""
    return [
        event.log_time / 1e9 if event.t is None else event.t
        for event in team.events
        if event.topic == team.mark
    ]


def config_where(team: TeamLog, source: str) -> str:
    """Where ``team``'s recorded ``/config`` is, as the errors about it name it."""
    return f"{source} {team.prefix or '(no prefix)'}/config"


def _mark(team: TeamLog, source: str) -> str:
    """The topic of ``team``'s tick marks; ``ConfigError`` when it has none."""
    mark = team.mark
    if mark is None:
        expected = "the ticks' marks (no /world or /decisions recorded)"
        raise ConfigError(source, f"{team.prefix}/world", expected)
    return mark


def replay_log(log: RecordingLog) -> list[TeamReplay]:
    """Every team of the recording, replayed one after the other."""
    return [replay_team(team, log.source, finished=log.finished) for team in log.teams]
