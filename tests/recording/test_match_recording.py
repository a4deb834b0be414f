"""A recorded in-process match: every topic of both teams in the file, the datagrams exactly as the stacks got
them, and the same match as without recording."""

from __future__ import annotations

import base64
import hashlib
import io
import json
import subprocess
import sys
from pathlib import Path

from mcap.reader import make_reader

from firmware_proto import RadioFrame, frames
from robostack.errors import DecodeError
from robostack.model.world import TeamColor
from robostack.recording import Recorder, TeamRecorder, channels, schemas
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from robostack.vision.codec import VisionPacket
from sim.injection import parse_fault
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from sim.teams import parse_team

OPTIONS = MatchOptions(MATCHES["2v2"], duration_s=2.0, seed=3)


def _teams() -> dict[TeamColor, Team]:
    return {
        TeamColor.YELLOW: OrderedTeam(),
        TeamColor.BLUE: parse_team("baseline", "--blue").make(TeamColor.BLUE, 3),
    }


def _play(record: Path | None) -> tuple[str, dict[str, int], list[bytes]]:
    """The match's fingerprint (every tick's commands, decisions, truth), its score, yellow's vision input."""
    digest = hashlib.sha256()
    seen: list[bytes] = []
    with InProcessMatch(OPTIONS, _teams(), record=None if record is None else str(record)) as match:
        pipeline = match.pipelines[TeamColor.YELLOW]
        received = pipeline.vision

        def vision(datagram: bytes, now: float, decoded: VisionPacket | DecodeError | None = None) -> bool:
            seen.append(datagram)
            return received(datagram, now, decoded)

        pipeline.vision = vision  # type: ignore[method-assign]

        def observe(match: InProcessMatch) -> None:
            ticks = [match.last_ticks[color] for color in (TeamColor.YELLOW, TeamColor.BLUE)]
            digest.update(repr(([(t.commands, t.decisions) for t in ticks], match.field.truth)).encode())

        result = match.run(observe=observe)
    return digest.hexdigest(), result.score, seen


def test_a_recorded_match_has_every_topic_and_plays_the_same(tmp_path: Path) -> None:
    path = tmp_path / "match.mcap"
    recorded = _play(path)
    plain = _play(None)
    assert recorded[:2] == plain[:2]  # the same decisions, commands, physics and score

    with path.open("rb") as file:
        reader = make_reader(file)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        counts = {
            summary.channels[channel].topic: count
            for channel, count in summary.statistics.channel_message_counts.items()
        }
        # every channel but /radio/link: a match's links never change
        expected = {
            f"/{team}{topic}"
            for team in ("yellow", "blue")
            for topic in channels()
            if topic != schemas.RADIO_LINK
        }
        assert set(counts) == expected
        assert all(count > 0 for count in counts.values()), counts
        assert (
            counts["/yellow/world"] == counts["/yellow/decisions"] == counts["/yellow/foxglove/scene"] == 200
        )
        file.seek(0)
        by_topic: dict[str, list[bytes]] = {}
        for _, channel, message in make_reader(file).iter_messages(log_time_order=False):
            by_topic.setdefault(channel.topic, []).append(message.data)
    assert by_topic["/yellow/vision/wrapper"] == recorded[2]  # exactly as received, in order
    decisions = [json.loads(data) for data in by_topic["/yellow/decisions"]]
    assert any(robot["active"] for document in decisions for robot in document["robots"])
    sent = [
        frames.decode(base64.b64decode(json.loads(data)["data"])) for data in by_topic["/yellow/radio/tx"]
    ]
    commands = [frame for frame in sent if isinstance(frame, RadioFrame)]
    assert len(commands) == len(sent)
    assert [frame.seq for frame in commands] == list(range(len(sent)))  # every frame, the stop frames last
    config = json.loads(by_topic["/yellow/config"][0])
    assert config["team"]["type"].endswith("OrderedTeam") and "running" in config["team"]["orderings"]


def test_diagnostics_carry_the_alerts_and_the_counters(tmp_path: Path) -> None:
    """A vision outage at 1 s: yellow's /diagnostics say so at once (not at the next 1 s report), then clear."""
    path = tmp_path / "outage.mcap"
    options = MatchOptions(
        MATCHES["2v2"], duration_s=2.0, seed=3, inject=(parse_fault("vision-outage@1:0.5"),)
    )
    with InProcessMatch(options, record=str(path)) as match:
        match.run()
    with path.open("rb") as file:
        documents = [
            json.loads(message.data)
            for _, _, message in make_reader(file).iter_messages(topics=["/yellow/diagnostics"])
        ]
    alerts = [
        (alert["kind"], alert["raised"], alert["t"]) for document in documents for alert in document["alerts"]
    ]
    stale = [(raised, t) for kind, raised, t in alerts if kind == "vision_stale"]
    assert [raised for raised, _ in stale] == [
        True,
        False,
        True,
        False,
    ]  # before the first frame, and the outage
    raised_at = stale[2][1]
    assert 1.0 < raised_at < 1.5
    assert any(document["t"] == raised_at for document in documents)  # reported in the tick it was raised
    assert set(documents[-1]["rejected"]) == {"pipeline", "tracker", "game"}
    assert all(document["link_state"] in {"unknown", "ok", "lost", "downlink_lost"} for document in documents)


def test_one_team_has_the_bare_topics_and_detaching_stops_the_recording() -> None:
    """The field daemon's shape: one team, prefix "", topics as the issue names them."""
    output = io.BytesIO()
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=0.5, seed=3)) as match:
        recorder = Recorder(output, clock=match._clock)
        pipeline = match.pipelines[TeamColor.BLUE]
        team = TeamRecorder(recorder, pipeline, clock=match._clock).attach()
        for _ in range(20):
            match.step()
        team.detach()
        team.detach()  # safe twice
        assert pipeline.tap is None and pipeline.link is not None and pipeline.link.tap is None
        match.step()
        recorder.close()
    output.seek(0)
    counts: dict[str, int] = {}
    for _, channel, _ in make_reader(output).iter_messages():
        counts[channel.topic] = counts.get(channel.topic, 0) + 1
    assert set(counts) == set(channels()) - {schemas.RADIO_LINK}  # the match's link never changes
    assert counts["/world"] == counts["/decisions"] == 20  # nothing after detach


def test_the_same_match_recorded_by_two_processes_is_the_same_file(tmp_path: Path) -> None:
    """``robostack sim --record`` run twice with the same seed writes the same bytes: nothing in the file
    depends on the process (the radio cables' names) or on when the writer thread woke (where chunks end)."""
    files = [tmp_path / "first.mcap", tmp_path / "second.mcap"]
    for path in files:
        argv = ["sim", "--match", "2v2", "--duration", "1.5", "--seed", "4", "--record", str(path)]
        subprocess.run([sys.executable, "-m", "robostack.cli", *argv], check=True, capture_output=True)
    first, second = (path.read_bytes() for path in files)
    assert first == second
    with files[0].open("rb") as stream:
        assert len(list(make_reader(stream).iter_messages())) > 1000
