"""One team's whole control tick for 11 robots (issue 12: ``tick_11v11_median_us`` ≤ 500 µs).

A tick here is what the stack does for one camera frame: ``TeamPipeline.vision`` on a datagram that shows all
22 robots and the ball (decode, tracker update), the Referee datagrams that came since the tick before (10 Hz),
then ``TeamPipeline.tick`` (tracker snapshot, game state, ``to_world``, the order-based team's 11 decisions with
their control laws, safety, wire conversion) and the radio frame encoded and written to a ``pair://`` cable whose
far end is read, as a base station would.

The inputs are real: an 11v11 in-process match (order-based yellow against the baseline, seed 1) plays 8 s into
running play; yellow's pipeline is copied there, and the match plays on while the truth of every control period
and every Referee datagram are kept; one ceiling camera over the whole field (the realistic profile's noise and
false balls, no drops, 100 Hz) then films that truth. Each call feeds the copy the next frame; when the frames
run out a fresh copy starts again from the first (times never go back).

Reference, timed alternately with it: the parts alone on the same frames (:class:`_Parts`); the ratio, below 1,
is the parts' share of the tick, and what is left is the glue (game state, ``to_world``, safety, wire
conversion, the link).
"""

from __future__ import annotations

import copy
import dataclasses
import logging

from firmware_proto import RadioFrame, frames
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import TeamPipeline, Tick
from robostack.radio import open_link
from robostack.radio.pair import open_end
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from robostack.vision.codec import decode_vision
from sim.camera import PROFILES, CameraSystem
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from sim.truth import Truth
from tools.benchmarks.harness import Comparison

WARM_UP_S = 8.0  # sim seconds played before the copy: running play, robots spread over the field
FILMED_S = 6.0  # sim seconds of frames; a full run uses about 350 of the 600
CAMERA_HZ = 100.0
CABLE = "pair://bench-tick-11v11"


class _RefereeTap:
    """A pipeline tap that keeps the Referee datagrams with their receive times (the camera frames are filmed
    apart, by one camera over the whole field)."""

    def __init__(self) -> None:
        self.received: list[tuple[float, bytes]] = []

    def vision(self, datagram: bytes, now: float) -> None:
        pass

    def referee(self, datagram: bytes, now: float) -> None:
        self.received.append((now, datagram))

    def ticked(self, pipeline: TeamPipeline, tick: Tick) -> None:
        pass

    def linked(self, pipeline: TeamPipeline, now: float, why: str) -> None:
        pass


Step = tuple[float, list[bytes], bytes]
"""One tick's input: the receive time, the Referee datagrams since the tick before, the camera frame."""


def _steps(referee: list[tuple[float, bytes]], frames: list[tuple[float, bytes]]) -> list[Step]:
    out, pending = [], iter(referee)
    waiting = next(pending, None)
    for t, frame in frames:
        since = []
        while waiting is not None and waiting[0] <= t:
            since.append(waiting[1])
            waiting = next(pending, None)
        out.append((t, since, frame))
    return out


def _film(truths: list[Truth], geometry: FieldGeometry, seed: int = 7) -> list[tuple[float, bytes]]:
    """One camera over the whole field films ``truths``: every robot in every frame."""
    profile = dataclasses.replace(PROFILES["realistic"], rate_hz=CAMERA_HZ, rates_hz=(), drop_probability=0.0)
    camera = CameraSystem(geometry, profile, seed=seed, cameras=1)
    camera.tick(truths[0])  # the frames a camera started at sim time 0 would have taken so far: not used
    camera.due(truths[0].time)
    frames = []
    for truth in truths[1:]:
        camera.tick(truth)
        frames += [(truth.time, datagram) for datagram in camera.due(truth.time)]
    return frames


def _inputs() -> tuple[TeamPipeline, list[Step]]:
    """Yellow's pipeline at ``WARM_UP_S`` (no link) and what it receives in the next ``FILMED_S`` seconds."""
    logging.getLogger("robostack").setLevel(logging.ERROR)  # the stacks' alerts while the match plays
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}
    kind = MATCHES["11v11"]
    options = MatchOptions(kind, duration_s=3600.0, seed=1)
    tap = _RefereeTap()
    with InProcessMatch(options, teams, share_vision=False) as match:  # a pipeline that stands alone
        for _ in range(round(WARM_UP_S * options.control_hz)):
            match.step()
        pipeline = match.pipelines[TeamColor.YELLOW]
        link, pipeline.link = pipeline.link, None
        template = copy.deepcopy(pipeline)
        pipeline.link, pipeline.tap = link, tap
        truths = [match.field.truth]
        for _ in range(round(FILMED_S * options.control_hz)):
            match.step()
            truths.append(match.field.truth)
        pipeline.tap = None
    return template, _steps(tap.received, _film(truths, kind.geometry))


class _Ticking:
    """A copy of the template pipeline fed one step per call; a fresh copy when the steps run out."""

    def __init__(self, template: TeamPipeline, steps: list[Step]) -> None:
        self.template, self.steps = template, steps
        self.link = open_link(CABLE, clock=lambda: 0.0, stop_robots=range(MATCHES["11v11"].robots))
        self.station = open_end(CABLE)  # both stay open for the benchmark run (a process-lifetime fixture)
        self.pipeline, self.index = template, len(steps)

    def __call__(self) -> None:
        if self.index >= len(self.steps):
            self.pipeline, self.index = copy.deepcopy(self.template), 0
            self.pipeline.link = self.link
        t, referee, frame = self.steps[self.index]
        self.index += 1
        pipeline = self.pipeline
        for datagram in referee:
            pipeline.referee(datagram, t)
        pipeline.vision(frame, t)
        pipeline.tick(t)
        self.station.read(self.station.in_waiting)


class _Parts:
    """The same steps through the parts alone, on copies of the template's tracker and team: decode, tracker
    update and snapshot, ``OrderedTeam.decide`` on the world and game state the whole tick had, the radio
    frame of the tick's wire records encoded. The glue is what the whole tick costs above this."""

    def __init__(self, template: TeamPipeline, steps: list[Step]) -> None:
        self.template, self.steps = template, steps
        self.ticks = self._ticks()
        self.tracker, self.team, self.index = template.tracker, template.team, len(steps)

    def _ticks(self) -> list[Tick]:
        """What the whole pipeline decided at each step (the inputs of the decision and of the frame)."""
        pipeline, ticks = copy.deepcopy(self.template), []
        for t, referee, frame in self.steps:
            for datagram in referee:
                pipeline.referee(datagram, t)
            pipeline.vision(frame, t)
            ticks.append(pipeline.tick(t))
        return ticks

    def __call__(self) -> None:
        if self.index >= len(self.steps):
            self.tracker, self.team = copy.deepcopy((self.template.tracker, self.template.team))
            self.index = 0
        t, _, frame = self.steps[self.index]
        tick = self.ticks[self.index]
        self.index += 1
        packet = decode_vision(frame)
        if packet.detection is not None:
            self.tracker.update(packet.detection, t)
        self.tracker.snapshot(t)
        if tick.world is not None:
            self.team.decide(tick.world, tick.game)
        frames.encode(RadioFrame(self.index & 0xFFFF, tick.wire))


def comparisons() -> list[Comparison]:
    template, steps = _inputs()
    if template.game.state(steps[0][0]).phase.name != "RUNNING":
        raise RuntimeError("bench_tick: the 11v11 match did not reach running play")
    one_tick, parts = _Ticking(template, steps), _Parts(template, steps)
    if sum(tick.world is not None and len(tick.decisions) == 11 for tick in parts.ticks) < len(steps) - 1:
        raise RuntimeError("bench_tick: the pipeline did not decide for all 11 robots at every frame")
    robots = len(decode_vision(steps[0][2]).detection.robots)  # type: ignore[union-attr]
    return [
        Comparison(
            f"one team's tick, 11v11 ({robots} robots in the frame, 11 order-based decisions)",
            "decode + track + game state + OrderedTeam + safety + radio frame (TeamPipeline)",
            one_tick,
            "the parts alone on the same frames: decode, tracker, OrderedTeam.decide, frame encode",
            parts,
            unit="camera frame",
            key="tick_11v11",
        )
    ]
