"""One decode and one tracker for both stacks of an in-process match: the same match as with one each, byte for
byte, and off wherever the two trackers could differ."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import itertools

import pytest

from robostack.errors import DecodeError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig, SharedVision, TeamPipeline
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from robostack.vision.tracker_config import TrackerConfig
from sim import endpoints
from sim.injection import FaultKind, InjectedFault, parse_fault
from sim.runner import COLORS, MATCHES, InProcessMatch, MatchOptions, MatchResult, vision_sharing_off

# every vision fault there is, on the field both teams watch: a frame gap, a camera clock jump, a refused field
FAULTS = tuple(
    parse_fault(text) for text in ("vision-outage@1.5:0.4", "clock-spoof@2.2", "tiny-geometry@2.6")
)
OPTIONS = MatchOptions(MATCHES["2v2"], duration_s=4.0, seed=7, inject=FAULTS)


def _teams() -> dict[TeamColor, Team]:
    return {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}


@pytest.fixture(autouse=True)
def _reproducible_files(monkeypatch: pytest.MonkeyPatch) -> None:
    """Two plays of one match in one process write the same file once the radio cables get the same names
    (they are in the recording; two processes number them alike). The recorder's chunks end by log time, so
    they need nothing (asserted below: the 4 s recording has flushed chunks)."""
    monkeypatch.setattr(endpoints, "_names", itertools.count())


def _play(
    share: bool, options: MatchOptions = OPTIONS, stop_sharing_at: int | None = None
) -> tuple[MatchResult, str, bytes, list[object]]:
    """The result, a hash of both teams' ticks (world, game state, commands, decisions, wire) and the field's
    truth every tick, the recording, and both teams' alerts."""
    endpoints._names = itertools.count()  # the cables' names as in the other play (the fixture restores it)
    digest = hashlib.sha256()
    recording = io.BytesIO()
    with InProcessMatch(options, _teams(), record=recording, share_vision=share) as match:
        assert match.vision_shared is share
        for index in range(round(options.duration_s * 100)):
            if index == stop_sharing_at:
                match.stop_sharing_vision("test")
                assert not match.vision_shared
            match.step()
            digest.update(repr(([match.last_ticks[color] for color in COLORS], match.field.truth)).encode())
        result = match.result()
        alerts: list[object] = [match.pipelines[color].alerts for color in COLORS]
        recorder = match.recorder
    assert recorder is not None and recorder.dropped == 0 and recorder.flushes >= 4
    return result, digest.hexdigest(), recording.getvalue(), alerts


def test_a_shared_vision_match_is_the_same_match_byte_for_byte() -> None:
    shared, alone = _play(True), _play(False)
    assert shared[0] == alone[0]  # score, radio, rule violations, every input_rejected count, fault reports
    assert shared[1] == alone[1]  # every tick of both teams and the truth
    assert shared[2] == alone[2]  # the recording
    assert shared[3] == alone[3]
    rejected = shared[0].input_rejected
    # the faults were met, and each team still counts its own refusals and the tracker's drops
    assert rejected["yellow.vision_geometry_refused"] == rejected["blue.vision_geometry_refused"] == 1
    assert rejected["yellow.camera_clock_jump"] == rejected["blue.camera_clock_jump"] >= 1


def test_sharing_stopped_mid_match_plays_on_as_if_it_never_was() -> None:
    assert _play(True, stop_sharing_at=180)[:3] == _play(False)[:3]


def test_equal_configs_and_field_faults_share() -> None:
    configs = _configs()
    assert vision_sharing_off(configs, FAULTS) is None
    with InProcessMatch(OPTIONS, _teams()) as match:
        assert match.vision_shared and match.vision_sharing == "on"
        yellow, blue = (match.pipelines[color] for color in COLORS)
        assert (
            yellow.tracker is blue.tracker and yellow.game is not blue.game and yellow.stats is not blue.stats
        )


def test_different_tracker_configs_do_not_share() -> None:
    configs = _configs()
    configs[TeamColor.BLUE] = dataclasses.replace(
        configs[TeamColor.BLUE], tracker=TrackerConfig(min_confidence=0.5)
    )
    assert vision_sharing_off(configs, ()) == "the teams' tracker configs differ"


def test_different_fields_do_not_share() -> None:
    configs = _configs()
    configs[TeamColor.BLUE] = dataclasses.replace(
        configs[TeamColor.BLUE], geometry=FieldGeometry.division_a()
    )
    assert vision_sharing_off(configs, ()) == "the teams' fields differ"


def test_forced_off_does_not_share() -> None:
    with InProcessMatch(OPTIONS, _teams(), share_vision=False) as match:
        assert not match.vision_shared and match.vision_sharing == "off by share_vision=False"
        yellow, blue = (match.pipelines[color] for color in COLORS)
        assert yellow.tracker is not blue.tracker


def test_no_fault_gives_one_team_other_vision_datagrams_today() -> None:
    # The premise of the sharing (sim.injection): the vision kinds hit the field, the one-team kinds a radio or a
    # robot. A kind that is both must make splits_vision true, and then the sharing goes off (the next test).
    assert not any(kind.vision and kind.one_team for kind in FaultKind)
    assert {kind for kind in FaultKind if kind.vision} == {fault.kind for fault in FAULTS}
    assert not any(fault.splits_vision for fault in FAULTS)


def test_a_fault_on_one_teams_vision_turns_the_sharing_off(monkeypatch: pytest.MonkeyPatch) -> None:
    # No such fault exists (above): a vision outage stands in for one.
    monkeypatch.setattr(InjectedFault, "splits_vision", property(lambda f: f.kind is FaultKind.VISION_OUTAGE))
    outage = parse_fault("vision-outage@1:0.5")
    assert vision_sharing_off(_configs(), (outage,)) == "vision-outage@1:0.5 changes one team's vision only"
    with InProcessMatch(dataclasses.replace(OPTIONS, inject=(outage,)), _teams()) as match:
        assert not match.vision_shared
    with InProcessMatch(dataclasses.replace(OPTIONS, inject=()), _teams()) as match:
        match.step()
        assert match.vision_shared
        match.inject(outage)  # mid-match: each stack goes on with a copy of the tracker
        assert match.shared_vision is None and match.vision_sharing.startswith("vision-outage@1:0.5")
        yellow, blue = (match.pipelines[color] for color in COLORS)
        assert yellow.tracker is not blue.tracker and yellow.tracker.last_used == blue.tracker.last_used
        match.step()


def _configs() -> dict[TeamColor, PipelineConfig]:
    kind = OPTIONS.kind
    return {
        color: PipelineConfig(
            GameStateConfig(our_color=color, division=kind.division), geometry=kind.geometry
        )
        for color in COLORS
    }


def _datagrams() -> list[tuple[bytes, float]]:
    """The vision datagrams of the first half second of a match, with their receive times."""
    received: list[tuple[bytes, float]] = []
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=1.0, seed=3), share_vision=False) as match:
        pipeline = match.pipelines[TeamColor.YELLOW]
        original = pipeline.vision

        def vision(datagram: bytes, now: float, decoded: object = None) -> bool:
            received.append((datagram, now))
            return original(datagram, now)

        pipeline.vision = vision  # type: ignore[method-assign]
        for _ in range(50):
            match.step()
    return received


def test_two_pipelines_on_one_shared_vision_tick_as_two_alone() -> None:
    configs = _configs()
    shared = SharedVision(configs[TeamColor.YELLOW].tracker, configs[TeamColor.YELLOW].geometry)
    together = {color: TeamPipeline(configs[color], BaselineTeam(), shared=shared) for color in COLORS}
    alone = {color: TeamPipeline(configs[color], BaselineTeam()) for color in COLORS}
    datagrams = _datagrams()
    assert len(datagrams) > 20
    for datagram, now in datagrams:
        decoded = shared.decode(datagram, now)
        for color in COLORS:
            assert together[color].vision(datagram, now, decoded) == alone[color].vision(datagram, now)
        for color in COLORS:
            assert together[color].tick(now + 0.001) == alone[color].tick(now + 0.001)
    assert together[TeamColor.YELLOW].rejected() == alone[TeamColor.YELLOW].rejected()


def test_the_shared_snapshot_is_made_once_per_now_and_anew_after_a_frame() -> None:
    config = _configs()[TeamColor.YELLOW]
    shared = SharedVision(config.tracker, config.geometry)
    (first, t1), (second, t2) = _datagrams()[:2]
    shared.decode(first, t1)
    snapshot = shared.snapshot(t1)
    assert shared.snapshot(t1) is snapshot
    assert shared.snapshot(t1 + 0.01) is not snapshot
    again = shared.snapshot(t1)
    assert again == snapshot and again is not snapshot
    shared.decode(second, t2)
    assert shared.snapshot(t1) is not again


def test_a_sharing_pipeline_refuses_an_undecoded_datagram_and_a_stranger_tracker() -> None:
    config = _configs()[TeamColor.YELLOW]
    shared = SharedVision(config.tracker, config.geometry)
    pipeline = TeamPipeline(config, BaselineTeam(), shared=shared)
    datagram, now = _datagrams()[0]
    with pytest.raises(ValueError, match=r"SharedVision\.decode"):
        pipeline.vision(datagram, now)
    stranger = SharedVision(TrackerConfig(min_confidence=0.5), config.geometry)
    with pytest.raises(ValueError, match="another tracker config or field"):
        TeamPipeline(config, BaselineTeam(), shared=stranger)


def test_a_decode_error_handed_over_is_counted_as_one_found_by_the_pipeline() -> None:
    config = _configs()[TeamColor.YELLOW]
    shared = SharedVision(config.tracker, config.geometry)
    decoded = shared.decode(b"\xff\xff not protobuf", 1.0)
    assert isinstance(decoded, DecodeError)
    pipeline, alone = (
        TeamPipeline(config, BaselineTeam(), shared=shared),
        TeamPipeline(config, BaselineTeam()),
    )
    assert not pipeline.vision(b"\xff\xff not protobuf", 1.0, decoded)
    assert not alone.vision(b"\xff\xff not protobuf", 1.0)
    assert pipeline.stats.as_dict() == alone.stats.as_dict() != {}
