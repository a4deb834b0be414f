"""A fingerprint of what the order-based team decides, tick by tick, in three seeded matches (issue 9).

Speed work on the decision must leave every decision and command unchanged to the last bit of every float: the
matches are chaotic, so one changed bit shows up as a changed game a few ticks later. This plays a 20 s 5v5, a
10 s 11v11 and a 20 s 2v2 match (``OrderedTeam`` yellow against ``BaselineTeam`` blue; the 2v2, whose teams have
one field robot each, is ``make sim``'s and takes paths the others do not) and hashes, every control tick, the
order-based team's commands and decisions and the simulated field's truth (``repr`` of each record: floats in
full precision). Run it before and after a change; the hashes must agree::

    .venv/bin/python -m tools.decision_trace
"""

from __future__ import annotations

import argparse
import hashlib

from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions

MATCHES_TRACED = (("5v5", 20.0, 1), ("11v11", 10.0, 2), ("2v2", 20.0, 1))
"""(match, sim seconds, seed) of each traced match."""


def trace(match_name: str, duration_s: float, seed: int) -> str:
    """The SHA-256 (hex) of every tick's ordered-team commands and decisions and the field's truth."""
    digest = hashlib.sha256()
    ordered = TeamColor.YELLOW
    teams: dict[TeamColor, Team] = {ordered: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}
    options = MatchOptions(MATCHES[match_name], duration_s=duration_s, seed=seed)
    with InProcessMatch(options, teams) as match:

        def observe(match: InProcessMatch) -> None:
            tick = match.last_ticks[ordered]
            digest.update(repr((tick.commands, tick.decisions, match.field.truth)).encode())

        match.run(observe=observe)
    return digest.hexdigest()


def main(argv: list[str] | None = None) -> None:
    description = (__doc__ or "").split("\n\n")[0]
    argparse.ArgumentParser(prog="python -m tools.decision_trace", description=description).parse_args(argv)
    for match_name, duration_s, seed in MATCHES_TRACED:
        print(f"{match_name} {duration_s:g} s seed {seed}: {trace(match_name, duration_s, seed)}")


if __name__ == "__main__":
    main()
