"""``robostack sim``: play a match in-process (``robostack sim --match 2v2``), or serve the simulated field to
another process (``robostack sim serve``).

This module lives in ``sim/`` because ``robostack`` never imports or names the simulator: it registers itself as
the ``sim`` entry point of ``robostack.commands`` (pyproject.toml), and ``robostack`` imports it when
``robostack sim`` is run. It reads the wall clock to report how much faster than real time the match ran, and
to pace it (``--speed``, and real time with ``--foxglove``, so that a person watches a match at its own pace).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, Literal

from robostack.cli._common import Parser, add_foxglove_option, print_json, seconds, seed
from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.recording.output import check_writable
from sim.camera import PROFILES
from sim.endpoints import virtual_can_channel
from sim.game_stats import GameStats, shares
from sim.injection import FAULT_FORMAT, FaultKind, InjectedFault, parse_fault
from sim.pacing import Pacer
from sim.runner import MATCHES, RADIOS, InProcessMatch, MatchOptions, MatchResult
from sim.teams import described, parse_team

if TYPE_CHECKING:
    from robostack.recording.live import LiveView

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "the simulated field: play an in-process match, or serve it to another process"


def _match(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    # The stack's adapters log dropped input at a bounded rate; a match summary shows them only on request.
    logging.basicConfig(
        level=logging.WARNING if args.verbose else logging.ERROR, format=f"{parser.prog}: %(message)s"
    )
    faults = _faults(args, parser)
    if args.record is not None:
        check_writable(args.record, "--record")  # the recorder's thread would find out after the match
    options = MatchOptions(
        MATCHES[args.match], duration_s=args.duration, seed=args.seed, camera=args.camera, inject=faults
    )
    specs = {YELLOW: parse_team(args.yellow, "--yellow"), BLUE: parse_team(args.blue, "--blue")}
    teams = {color: spec.make(color, args.seed) for color, spec in specs.items()}
    speed = _speed(args, parser)
    live = _live(args.foxglove, parser.prog, speed, verbose=args.verbose)
    if live is False:
        return 2
    start = time.perf_counter()
    try:
        with InProcessMatch(options, teams, radio=args.radio, record=args.record, live=live) as match:
            stats = GameStats.of(match)
            observe: Callable[[InProcessMatch], None] = stats.observe
            if not math.isinf(speed):
                observe = _paced(stats.observe, Pacer(speed, match.time))
            # Watching live and seen enough: Ctrl-C ends the match after the tick it came in, and the match so
            # far is reported and closed as usual (the signal only sets a flag: an exception raised wherever
            # the main thread happened to be could leave a lock of the recorder or the live view held).
            with _interrupt_between_ticks() as interrupted:
                try:
                    result = match.run(observe=_until(interrupted, observe))
                except (_CtrlCError, KeyboardInterrupt):
                    result = match.result()
    finally:
        if live is not None:
            live.close()
    wall = time.perf_counter() - start
    recording = _recording(match, args.record)
    report = {
        "score": result.score,
        "sim_time_s": round(result.sim_time_s, 6),
        "wall_time_s": round(wall, 3),
        "realtime_factor": round(result.sim_time_s / wall, 2) if wall > 0 else None,
        "radio": result.radio,
        "rule_violations": result.rule_violations,
        "watchdog_stops": result.watchdog_stops,
        "teams": {color.name.lower(): str(spec) for color, spec in specs.items()},
        "ea_share": {color.name.lower(): shares(stats.ea_time_s.get(color, {})) for color in specs},
    }
    if faults:
        report["faults"] = [fault.as_dict() for fault in result.faults]
    if recording is not None:
        report["recording"] = recording
    if live is not None:
        report["live"] = live.stats()
    if args.json:
        print_json(report)
    else:
        _print_text(args, result, report)
        if live is not None:
            print(f"live view on {live.url}: {live.sent} messages sent to viewers, {live.dropped} dropped")
    return 1 if recording is not None and recording["error"] is not None else 0


def _print_text(args: argparse.Namespace, result: MatchResult, report: dict[str, Any]) -> None:
    score, teams = result.score, report["teams"]
    violations = ", ".join(f"{kind} {count}" for kind, count in result.rule_violations.items()) or "none"
    print(
        f"{args.match}, {result.sim_time_s:g} s of sim time in {report['wall_time_s']:.2f} s "
        f"({report['realtime_factor']}x real time), seed {args.seed}, camera {args.camera}, radio {args.radio}"
    )
    print(f"score: yellow ({teams['yellow']}) {score['yellow']} : {score['blue']} blue ({teams['blue']})")
    watchdog = ", ".join(f"{team} {count}" for team, count in result.watchdog_stops.items())
    print(
        f"radio: {result.radio['frames']} frames, {result.radio['errors']} errors, watchdog stops {watchdog}; "
        f"rule violations: {violations}"
    )
    for fault in result.faults:
        print(fault.summary())
    for color, share in report["ea_share"].items():
        if share:  # a team of EAs: what its robots did, largest share first
            ranked = sorted(share.items(), key=lambda item: -item[1])
            print(f"{color} EA share: " + ", ".join(f"{name} {fraction:.1%}" for name, fraction in ranked))
    if args.verbose:
        dropped = ", ".join(f"{kind} {count}" for kind, count in sorted(result.input_rejected.items()))
        print(f"input the stacks dropped or flagged: {dropped or 'none'}")
    recording = report.get("recording")
    if recording is not None:
        failed = f", STOPPED: {recording['error']}" if recording["error"] else ""
        print(
            f"recorded {recording['messages']} messages to {args.record} ({recording['dropped']} dropped{failed})"
        )


def _speed(args: argparse.Namespace, parser: argparse.ArgumentParser) -> float:
    """Sim seconds per wall second: --speed, else real time for a person watching live, else unpaced (inf)."""
    if args.speed is None:
        return 1.0 if args.foxglove is not None else math.inf
    if not args.speed > 0:
        parser.error(f"--speed: expected sim seconds per wall second > 0 (inf: unpaced), got {args.speed:g}")
    return float(args.speed)


def _live(port: int | None, prog: str, speed: float, *, verbose: bool) -> LiveView | Literal[False] | None:
    """The live view --foxglove asked for (None without it; False, said on stderr, when it cannot listen)."""
    from robostack.cli._common import live_view, stderr
    from robostack.recording.live import LiveViewError

    try:
        return live_view(
            port, prog, verbose=verbose, pace="unpaced" if math.isinf(speed) else f"{speed:g}x real time"
        )
    except LiveViewError as error:
        stderr(f"{prog}: {error}")
        return False


class _CtrlCError(Exception):
    """Ctrl-C (SIGINT) came during the last tick."""


@contextlib.contextmanager
def _interrupt_between_ticks() -> Iterator[threading.Event]:
    """While the match runs, SIGINT sets the event instead of raising ``KeyboardInterrupt`` (main thread only;
    elsewhere the event never sets and Ctrl-C raises as usual)."""
    interrupted = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield interrupted
        return
    previous = signal.signal(signal.SIGINT, lambda signum, frame: interrupted.set())
    try:
        yield interrupted
    finally:
        signal.signal(signal.SIGINT, previous)


def _until(
    interrupted: threading.Event, observe: Callable[[InProcessMatch], None]
) -> Callable[[InProcessMatch], None]:
    def checked(match: InProcessMatch) -> None:
        observe(match)
        if interrupted.is_set():
            raise _CtrlCError

    return checked


def _paced(observe: Callable[[InProcessMatch], None], pacer: Pacer) -> Callable[[InProcessMatch], None]:
    def paced(match: InProcessMatch) -> None:
        observe(match)
        pacer.wait(match.time)

    return paced


def _recording(match: InProcessMatch, path: str | None) -> dict[str, object] | None:
    """What ``--record`` wrote: the file, its message count, the drops, the error that stopped it (or None)."""
    recorder = match.recorder
    if path is None or recorder is None:
        return None
    error = None if recorder.error is None else str(recorder.error)
    return {
        "file": path,
        "messages": recorder.written,
        "dropped": recorder.missing,
        "error": error,
    }


def _faults(args: argparse.Namespace, parser: argparse.ArgumentParser) -> tuple[InjectedFault, ...]:
    faults: list[InjectedFault] = []
    for text in args.fault:
        try:
            fault = parse_fault(text, "--fault")
        except ConfigError as error:
            parser.error(str(error))
        if args.duration is not None and fault.t >= args.duration:  # it would never act, and report "never"
            parser.error(
                f"--fault: {text}: expected a start before --duration {args.duration:g} s, got {fault.t:g}"
            )
        faults.append(fault)
    return tuple(faults)


def _add_fault_option(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar=FAULT_FORMAT,
        help=f"inject a fault at sim time T (repeatable){what}: "
        + ", ".join(kind.value for kind in FaultKind)
        + "; D a duration in s, ID a robot id (robot-dead@9:1); radio and robot faults hit yellow unless "
        "/blue follows (docs/decisions.md, Fault injection)",
    )


def _serve(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from robostack.cli._common import stderr
    from sim.serve import FieldServer
    from sim.serve_options import serve_options

    if args.sync_port is not None:
        return _serve_sync(args, parser)
    for option in ("vision_port", "referee_port"):
        if not 1 <= getattr(args, option) <= 65_535:
            parser.error(
                f"--{option.replace('_', '-')}: expected a UDP port 1..65535, got {getattr(args, option)}"
            )
    if not args.speed > 0:
        parser.error(f"--speed: expected a factor > 0, got {args.speed:g}")
    serving = serve_options(args, parser)
    logging.basicConfig(level=logging.WARNING, format=f"{parser.prog}: %(message)s")
    options = MatchOptions(
        MATCHES[args.match],
        duration_s=args.duration or 600.0,
        seed=args.seed,
        camera=args.camera,
        inject=_faults(args, parser),
        field_lines=serving.field_lines,
    )
    simulation = None if args.no_simulation_protocol else args.simulation_port
    try:
        server = FieldServer(
            options,
            vision_port=args.vision_port,
            referee_port=args.referee_port,
            radio=args.radio,
            simulation_port=simulation,
            grsim_port=serving.grsim_port,
            grsim_status_ports=serving.grsim_status_ports,
            admission=serving.admission,
        )
    except OSError as error:
        stderr(f"{parser.prog}: cannot open the simulated field: {error}")
        return 2
    with server:
        print_json(server.info())  # flushed: the line a supervising process waits for
        pacer = Pacer(args.speed, server.time)
        try:
            while args.duration is None or server.time < args.duration - 1e-9:
                requested = server.step()
                if requested is not None and requested > 0:  # the simulation protocol asked for a new speed
                    pacer.reset(requested, server.time)
                pacer.wait(server.time)
        except KeyboardInterrupt:
            pass
    return 0


def _serve_sync(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """``sim serve --sync-port P``: the field stepped by one TCP client (``sim.sync_server``), not paced."""
    from robostack.cli._common import stderr
    from sim.sync_server import SyncServer

    if not 0 <= args.sync_port <= 65_535:
        parser.error(f"--sync-port: expected a TCP port 0..65535 (0: any free one), got {args.sync_port}")
    if not 1 <= args.referee_port <= 65_535:
        parser.error(f"--referee-port: expected a UDP port 1..65535, got {args.referee_port}")
    if args.fault:
        parser.error("--fault: not with --sync-port (faults act on the free-running field's datagrams)")
    for flag, given in (("--grsim-port", args.grsim_port is not None), ("--tournament", args.tournament)):
        if given:  # grSim's commands and the admission of UDP senders: ports the stepped field does not open
            parser.error(
                f"{flag}: not with --sync-port (one TCP client steps the field; no UDP control ports)"
            )
    logging.basicConfig(level=logging.WARNING, format=f"{parser.prog}: %(message)s")
    kind = MATCHES[args.match]
    options = MatchOptions(kind, duration_s=args.duration or 600.0, seed=args.seed, camera=args.camera)
    team = YELLOW if args.sync_team == "yellow" else BLUE
    try:
        server = SyncServer(options, port=args.sync_port, team=team, referee_port=args.referee_port)
    except OSError as error:
        stderr(f"{parser.prog}: cannot open the sync port {args.sync_port}: {error}")
        return 2
    with server:
        print_json(server.info())  # flushed: the line a supervising process waits for
        try:
            while args.duration is None or server.time < args.duration - 1e-9:
                server.poll(0.2)
        except KeyboardInterrupt:
            pass
    return 0


def main(argv: Sequence[str], prog: str) -> int:
    if argv and argv[0] == "serve":
        return _serve_main(argv[1:], f"{prog} serve")
    parser = Parser(
        prog=prog,
        description="Play a match in one process: both teams' stacks against the simulated field "
        "on one sim clock, as fast as the CPU allows, with the real packets and radio bytes on every interface. "
        "The same seed plays the same match. Teams: " + described() + ".",
        epilog="robostack sim serve --help: the simulated field for a stack in another process",
    )
    parser.add_argument("--match", choices=sorted(MATCHES), default="2v2", help="match format (default 2v2)")
    parser.add_argument(
        "--duration",
        type=seconds("seconds of sim time"),
        default=60.0,
        help="seconds of sim time (default 60)",
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="seed of the world, cameras and links (default 0)"
    )
    parser.add_argument(
        "--camera", choices=sorted(PROFILES), default="realistic", help="camera profile (default realistic)"
    )
    parser.add_argument(
        "--radio",
        choices=list(RADIOS),
        default="pair",
        help="how each stack reaches its base station: pair (in-process cable, default), pty (a real pty "
        "opened through pyserial), can (python-can virtual bus); the same seed plays the same match on each",
    )
    parser.add_argument("--yellow", default="baseline", help="the yellow team (default baseline); see above")
    parser.add_argument("--blue", default="baseline", help="the blue team (default baseline)")
    _add_fault_option(parser, " and measure what the stacks did")
    parser.add_argument(
        "--record",
        metavar="FILE.mcap",
        help="record both stacks (every datagram, radio frame, world, decision, diagnostics) into one MCAP "
        "file, topics under /yellow and /blue; the match plays the same",
    )
    add_foxglove_option(parser, ", both teams; plays at real time unless --speed says otherwise")
    parser.add_argument(
        "--speed",
        type=float,
        help="sim seconds per wall second (inf: as fast as the CPU allows); default inf, or 1 with --foxglove",
    )
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    parser.add_argument("--verbose", action="store_true", help="show the adapters' rate-limited warnings")
    args = parser.parse_args(list(argv))
    return _match(args, parser)


def _serve_main(argv: Sequence[str], prog: str) -> int:
    from sim.serve_options import add_serve_options

    parser = Parser(
        prog=prog,
        description="Serve the simulated field in real time: SSL-Vision and Referee datagrams to 127.0.0.1, one "
        "radio pty per team, the SSL simulation protocol on 10300-10302, grSim's commands with --grsim-port. "
        "Prints one JSON line with the ports and the radio URLs, then runs until --duration or Ctrl-C.",
    )
    parser.add_argument("--match", choices=sorted(MATCHES), default="2v2", help="match format (default 2v2)")
    parser.add_argument("--vision-port", type=int, default=10006, help="UDP port on 127.0.0.1 for SSL-Vision")
    parser.add_argument("--referee-port", type=int, default=10003, help="UDP port on 127.0.0.1 for Referee")
    parser.add_argument(
        "--radio",
        type=_serve_radio,
        default="pty",
        help="base stations: pty (default), can (a fresh virtual channel per team) or can://virtual/<channel> "
        "(<channel>-yellow and <channel>-blue); the two CAN ones in-process only",
    )
    parser.add_argument(
        "--simulation-port",
        type=int,
        default=10300,
        help="simulation protocol control port (at most 65533); +1 blue, +2 yellow; 0: any free ones",
    )
    parser.add_argument(
        "--no-simulation-protocol", action="store_true", help="do not open the simulation ports"
    )
    parser.add_argument("--speed", type=float, default=1.0, help="sim seconds per wall second (default 1)")
    parser.add_argument(
        "--duration", type=seconds("seconds of sim time"), help="stop after this many seconds of sim time"
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of the world and the cameras (default 0)")
    parser.add_argument(
        "--camera", choices=sorted(PROFILES), default="realistic", help="camera profile (default realistic)"
    )
    _add_fault_option(parser, " (the stack in the other process reports it; nothing is measured here)")
    add_serve_options(parser)
    _add_sync_options(parser)
    args = parser.parse_args(list(argv))
    return _serve(args, parser)


def _serve_radio(text: str) -> str:
    """``sim serve --radio``: what its help names. Not ``memory`` or ``pair://``: cables within this process,
    which ``sim serve`` has for no stack (the in-process match's transports, ``robostack sim --radio``)."""
    if text in ("pty", "can") or virtual_can_channel(text) is not None:
        return text
    raise argparse.ArgumentTypeError(f"expected pty, can or can://virtual/<channel>, got {text!r}")


def _add_sync_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--sync-port",
        type=int,
        help="step the field from one TCP client on 127.0.0.1 (length-delimited SimulationSyncRequest, "
        "0: any free port) instead of running it: no pacing, no vision datagrams, no radio, no UDP simulation "
        "ports; Referee still goes to --referee-port (docs/decisions.md, Synchronous stepping)",
    )
    parser.add_argument(
        "--sync-team",
        choices=("blue", "yellow"),
        default="blue",
        help="the team the sync requests' robot_control drives (default blue)",
    )
