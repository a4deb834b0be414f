"""``TeamRecorder``: one ``TeamPipeline`` into a :class:`~robostack.recording.recorder.Recorder` (or any
:class:`~robostack.recording.recorder.MessageSink`).

It is the pipeline's tap (``TeamPipeline.tap``) and its link's (``RadioLink.tap``), so whatever drives the
pipeline — the in-process match, the field daemon, a replay — is recorded the same way, and nothing the
pipeline decides depends on whether it is recorded. Per team, under its ``prefix`` (``""`` for the field
daemon's one team, ``/yellow`` and ``/blue`` for both teams of an in-process match in one file):

- ``/vision/wrapper``, ``/referee``: every datagram exactly as received, at its receive time ``now``;
- ``/radio/tx``, ``/radio/rx``: every frame sent and received, at the stack's clock when it went or came;
- ``/radio/link``: every change of the pipeline's link (``TeamPipeline.replace_link``: the field daemon's port
  failed, ``down``, or was opened, ``open``, at start too), at its time: the replay does the same;
- ``/world``, ``/decisions``, ``/foxglove/scene``: every tick, at the tick's ``now``;
- ``/diagnostics``: every ``diagnostics_interval`` s of the tick clock, and at once on a new alert or a
  changed link state;
- ``/config``: once, when attached.

The control loop's share is the hand-over: the tick is immutable, so the JSON is made on the writer thread.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import partial

from robostack.pipeline import TeamPipeline, Tick
from robostack.recording import messages, scene, schemas
from robostack.recording.recorder import Clock, MessageSink

DIAGNOSTICS_INTERVAL = 1.0  # s of the tick clock between two diagnostics without news


def log_time_ns(t: float) -> int:
    """A time of the stack's clock (s) as an MCAP log time (ns); an absurd one (negative, NaN) is 0."""
    if not (math.isfinite(t) and t > 0):
        return 0
    return min(round(t * 1e9), (1 << 64) - 1)


class TeamRecorder:
    """Records ``pipeline`` (see the module docstring) from :meth:`attach` until :meth:`detach`."""

    def __init__(
        self,
        recorder: MessageSink,
        pipeline: TeamPipeline,
        *,
        clock: Clock,
        prefix: str = "",
        diagnostics_interval: float = DIAGNOSTICS_INTERVAL,
        link_url: str | None = None,
    ) -> None:
        if prefix and (not prefix.startswith("/") or prefix.endswith("/")):
            raise ValueError(f"prefix: expected '' or '/name', got {prefix!r}")
        self.recorder = recorder
        self.pipeline = pipeline
        self.prefix = prefix
        self._clock = clock
        self._team = described(pipeline.team)
        self._interval = diagnostics_interval
        specs = schemas.channels()
        handle = {topic: recorder.channel(prefix + topic, spec) for topic, spec in specs.items()}
        self._vision = handle[schemas.VISION]
        self._referee = handle[schemas.REFEREE]
        self._tx = handle[schemas.RADIO_TX]
        self._rx = handle[schemas.RADIO_RX]
        self._link = handle[schemas.RADIO_LINK]
        self._world = handle[schemas.WORLD]
        self._decisions = handle[schemas.DECISIONS]
        self._diagnostics = handle[schemas.DIAGNOSTICS]
        self._config = handle[schemas.CONFIG]
        self._scene = handle[schemas.SCENE]
        if link_url is None:
            link_url = pipeline.link.url if pipeline.link is not None else ""
        self._link_url = link_url  # the field daemon names its link even while it is down
        # the field daemon's datagram-to-radio latency since the previous /diagnostics (it knows; a tap does not)
        self.latency: Callable[[], Mapping[str, object]] | None = None
        self._last_diagnostics = -math.inf
        self._alerts_seen = 0
        self._link_state = pipeline.link_state

    def attach(self) -> TeamRecorder:
        """Start recording: the configuration now, then every input, tick and frame."""
        config = partial(
            messages.config_message, self.pipeline.config, {"type": _team_type(self.pipeline), **self._team}
        )
        self.recorder.record(self._config, log_time_ns(self._now()), config)
        self.pipeline.tap = self
        if self.pipeline.link is not None:
            self.pipeline.link.tap = self.radio
        return self

    def detach(self) -> None:
        """Stop recording this pipeline (the recorder stays open). Safe twice."""
        if self.pipeline.tap is self:
            self.pipeline.tap = None
        link = self.pipeline.link
        if link is not None and link.tap == self.radio:
            link.tap = None

    # ---- the taps (the caller's thread) ----

    def vision(self, datagram: bytes, now: float) -> None:
        self.recorder.record(self._vision, log_time_ns(now), bytes(datagram))

    def referee(self, datagram: bytes, now: float) -> None:
        self.recorder.record(self._referee, log_time_ns(now), bytes(datagram))

    def ticked(self, pipeline: TeamPipeline, tick: Tick) -> None:
        t = log_time_ns(tick.t)
        self.recorder.record(self._world, t, partial(messages.world_message, tick.t, tick.world, tick.game))
        self.recorder.record(self._decisions, t, partial(messages.decisions_message, tick.t, tick.decisions))
        self.recorder.record(
            self._scene, t, partial(scene.scene_message, tick.t, tick.world, tick.game, tick.decisions)
        )
        news = len(pipeline.alerts) > self._alerts_seen or pipeline.link_state is not self._link_state
        if news or not tick.t - self._last_diagnostics < self._interval:
            self._record_diagnostics(pipeline, tick.t)

    def _record_diagnostics(self, pipeline: TeamPipeline, t: float) -> None:
        rejected = pipeline.rejected()
        alerts = tuple(pipeline.alerts[self._alerts_seen :])
        self._alerts_seen = len(pipeline.alerts)
        self._link_state = pipeline.link_state
        self._last_diagnostics = t
        dropped = self.recorder.dropped
        latency = None if self.latency is None else self.latency()
        message = partial(
            messages.diagnostics_message,
            t,
            rejected,
            pipeline.link_state.value,
            alerts,
            dropped,
            latency=latency,
        )
        self.recorder.record(self._diagnostics, log_time_ns(t), message)

    def linked(self, pipeline: TeamPipeline, now: float, why: str) -> None:
        link = pipeline.link
        state = schemas.LINK_DOWN if link is None else schemas.LINK_OPEN
        url = self._link_url if link is None else link.url
        message = partial(messages.link_message, url, state, why)
        self.recorder.record(self._link, log_time_ns(now), message)

    def radio(self, direction: str, data: bytes) -> None:
        channel = self._tx if direction == "tx" else self._rx
        self.recorder.record(
            channel, log_time_ns(self._now()), partial(messages.radio_message, self._link_url, data)
        )

    def _now(self) -> float:
        try:
            return self._clock()
        except Exception:  # a tap never raises into the loop; the message keeps the time 0
            return 0.0


def described(team: object) -> dict[str, object]:
    """What ``/config`` says of a team beyond its type, read by attribute (this layer sees no policy): an
    order-based team's ordering file (``source``) and each game phase's ordering (``policies``' ``names``),
    which a replay rebuilds it from; nothing for another team."""
    source, policies = getattr(team, "source", None), getattr(team, "policies", None)
    if not isinstance(source, str) or not isinstance(policies, Mapping):
        return {}
    return {
        "ordering_file": source,
        "orderings": {key: list(policy.names) for key, policy in policies.items()},
    }


def _team_type(pipeline: TeamPipeline) -> str:
    kind = type(pipeline.team)
    return f"{kind.__module__}.{kind.__qualname__}"
