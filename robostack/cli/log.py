"""``robostack log``: official SSL log files (``.log``, ``.log.gz``) recorded at competitions, and our own MCAP
recordings (``robostack sim --record``)."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from robostack.cli._common import Parser, print_json, print_table, stderr

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "official SSL log files and MCAP recordings: info, recover, convert"


def _info(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if _is_mcap(args.file):
        return _mcap_info(args)
    from robostack.ssllog import LogReader
    from robostack.ssllog.summary import summarize

    with LogReader(args.file) as reader:
        summary = summarize(reader)
        indexed = reader.index() is not None
    cut = summary.truncated_at if summary.truncated else None
    read = f"read the {summary.records} whole records before the cut"
    _damage(args.file, cut, summary.gaps, summary.skipped_bytes, read)
    if args.json:
        print_json(summary.as_json())
        return 0
    print(
        f"{args.file}: {summary.records} records, {summary.duration_s:.3f} s{', indexed' if indexed else ''}"
    )
    print_table(
        [(name, count) for name, count in summary.messages.items() if count], header=("type", "count")
    )
    print(f"teams: {', '.join(summary.teams) if summary.teams else '(none seen)'}")
    if summary.gaps:
        print(f"corrupt: {summary.skipped_bytes} bytes skipped in {summary.gaps} stretches")
    if summary.undecodable_referee:
        print(f"{summary.undecodable_referee} Referee records could not be parsed")
    return 0


def _is_mcap(path: str) -> bool:
    """MCAP or SSL log by the content (the MCAP magic; gzip's or ``SSL_LOG_FILE``: an SSL log), by the name when
    the content is neither (empty, garbled, unreadable): the error then says what the name promised."""
    from robostack.recording.summary import is_mcap
    from robostack.ssllog.format import compressed_by_content

    return is_mcap(path) or (compressed_by_content(path) is None and path.lower().endswith(".mcap"))


def _damage(file: str, cut: int | None, gaps: int, skipped: int, kept: str) -> None:
    """What an SSL log's damage cost, on stderr: a cut (``kept`` says what was kept), corrupt stretches."""
    if cut is not None:
        stderr(f"{file}: truncated at byte {cut}; {kept}")
    if gaps:
        stderr(
            f"{file}: corrupt: skipped {skipped} bytes in {gaps} stretches "
            "(resynchronised on the next record header)"
        )


def _mcap_info(args: argparse.Namespace) -> int:
    from robostack.recording.summary import summarize

    summary = summarize(args.file)
    if not summary.finished:
        stderr(
            f"{args.file}: not finished (no summary: the recording was cut); counted the messages before the cut"
        )
    if args.json:
        print_json(summary.as_json())
        return 0
    state = "" if summary.finished else ", not finished"
    print(f"{args.file}: MCAP, {summary.messages} messages, {summary.duration_s:.3f} s{state}")
    print_table(
        [
            (channel.topic, channel.messages, f"{channel.schema_name} ({channel.schema_encoding})")
            for channel in summary.channels
        ],
        header=("topic", "count", "schema"),
    )
    return 0


def _recover(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from robostack.recording.recover import recover

    recovery = recover(args.file, args.output)
    end = recovery.end
    if args.json:
        print_json(recovery.as_json())
        return 0
    if end.finished:
        print(f"{args.file}: finished (read to its footer): rewrote all {end.size} bytes")
    elif end.lost_bytes:
        print(
            f"{args.file}: not finished, cut at byte {end.size}: salvaged the records before byte "
            f"{end.whole_until}, lost the {end.lost_bytes} bytes after it ({end.reason or 'the end of the data'})"
        )
    else:
        print(
            f"{args.file}: not finished, cut at byte {end.size}: salvaged every record, lost nothing "
            f"({end.reason or 'the end of the data'})"
        )
    print(
        f"{args.output}: {recovery.total} messages on {recovery.channels} channels, "
        f"{recovery.as_json()['duration_s']:.3f} s, finished and indexed"
    )
    print_table(sorted(recovery.messages.items()), header=("topic", "count"))
    if recovery.orphans:
        print(f"{recovery.orphans} messages dropped: their channel was not in the file")
    return 0


def _convert(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from robostack.recording.convert import convert

    conversion = convert(args.file, args.output)
    converted = "converted the records before the cut"
    _damage(args.file, conversion.truncated_at, conversion.gaps, conversion.skipped_bytes, converted)
    if args.json:
        print_json(conversion.as_json())
        return 0
    print(
        f"{args.output}: {conversion.total} messages of {conversion.records} records, "
        f"{conversion.duration_s:.3f} s"
    )
    print_table(sorted(conversion.messages.items()), header=("topic", "count"))
    if conversion.without_channel:
        kinds = ", ".join(f"{count} {kind}" for kind, count in sorted(conversion.without_channel.items()))
        print(f"not converted (no channel): {kinds}")
    if conversion.guessed:
        print(f"{conversion.guessed} records of unknown type settled by parsing")
    if conversion.gaps:
        print(f"corrupt: {conversion.skipped_bytes} bytes skipped in {conversion.gaps} stretches")
    return 0


def _rewriting(
    commands: Any, name: str, help: str, *, source: tuple[str, str], output: str, json_keys: str
) -> argparse.ArgumentParser:
    """A command that reads one file and writes another (``FILE -o OUTPUT [--json]``)."""
    command: argparse.ArgumentParser = commands.add_parser(name, help=help)
    command.add_argument("file", metavar=source[0], help=source[1])
    command.add_argument("-o", "--output", required=True, metavar=output, help="the file to write")
    command.add_argument("--json", action="store_true", help=f"print JSON: {json_keys}")
    command.set_defaults(parser=command)
    return command


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    info = commands.add_parser(
        "info", help="duration, message counts by type (SSL log) or by channel (MCAP), team names seen"
    )
    info.add_argument("file", metavar="FILE", help="an SSL log file (.log or .log.gz) or an MCAP recording")
    info.add_argument(
        "--json",
        action="store_true",
        help="print JSON: duration_s, messages, teams (and skipped, if corrupt); for MCAP: format, finished, "
        "duration_s, start_s, messages, channels",
    )
    info.set_defaults(run=_info, parser=info)
    _rewriting(
        commands,
        "recover",
        "rewrite an MCAP recording cut by a kill (no summary) as a finished, indexed file: every "
        "schema, channel and message before the cut",
        source=("BROKEN.mcap", "the cut recording"),
        output="FIXED.mcap",
        json_keys="source, output, finished and source_finished (the same: was the source read to its footer; the "
        "output always is finished and indexed), size, salvaged_bytes, lost_bytes, cut, messages, topics (messages "
        "per topic), duration_s",
    ).set_defaults(run=_recover)
    _rewriting(
        commands,
        "convert",
        "an official SSL log into MCAP with our recorder's channels (/vision/wrapper, /referee) and "
        "schemas, log time = each record's timestamp",
        source=("FILE.log", "an SSL log file (.log or .log.gz)"),
        output="FILE.mcap",
        json_keys="source, output, records, messages, duration_s, topics, without_channel (records per kind), "
        "guessed, skipped (gaps, bytes), truncated_at",
    ).set_defaults(run=_convert)
    args = parser.parse_args(list(argv))
    code: int = args.run(args, args.parser)
    return code
