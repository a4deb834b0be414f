"""The order-based team: the paper's Algorithm 1 picks every robot's EA, every tick, from an ordering file.

Per tick: one shared :class:`~robostack.soccer.context.Context` is built; the game phase names the ordering
(the file's ``order`` for running play, its ``[phases]`` tables for the rest, and ``phases.keeper`` for our
goalkeeper in running play); each robot's row of the robots × EAs admissibility is filled and
:func:`~robostack.core.policy.highest_true` picks the highest admissible EA of the row; each robot then
applies its EA's control law. Every robot's decision (admissible EAs, the active one, for how long, its ψ, the
mission flag) goes into the :class:`~robostack.soccer.team.TeamDecision`, and from there into the pipeline's
``Tick``. The only state kept between ticks is when each robot's active EA took over (for "how long"), read
from the world's clock: the decisions are a function of the inputs.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from itertools import compress
from pathlib import Path

from robostack.core.action import ElementaryAction
from robostack.core.errors import ConfigError
from robostack.core.planfile import load_phase_orderings
from robostack.core.policy import MISSION, OrderedPolicy, highest_true
from robostack.model.command import Command
from robostack.model.game import GamePhase, GameState
from robostack.model.world import Side, WorldState
from robostack.soccer import plays, setpieces
from robostack.soccer.context import Context, Me
from robostack.soccer.team import RobotDecision, TeamDecision

PAPER_ORDERING = Path(__file__).resolve().parent / "orderings" / "paper.toml"
"""The shipped ordering file: the paper's order for running play and one ordering per game phase."""

RUNNING = "running"
KEEPER = "keeper"
_SIDED = (
    GamePhase.PREPARE_KICKOFF,
    GamePhase.KICKOFF,
    GamePhase.FREE_KICK,
    GamePhase.PREPARE_PENALTY,
    GamePhase.PENALTY,
    GamePhase.BALL_PLACEMENT,
)
PHASE_KEYS = (
    "halt",
    "stop",
    "timeout",
    *(f"{phase.value}_{whose}" for phase in _SIDED for whose in ("ours", "theirs")),
    KEEPER,
)
"""The tables ``[phases]`` must hold: one per game phase (and side, where it matters), and the keeper's."""


def available_actions() -> dict[str, ElementaryAction[Me, Command]]:
    """Every EA this team knows, by name: the paper's nine and the set-piece EAs."""
    return {action.name: action for action in [*plays.actions(), *setpieces.actions()]}


def phase_key(game: GameState) -> str:
    """The ordering that applies in ``game``: ``running``, ``halt``, ``stop``, ``timeout`` or ``<phase>_ours`` /
    ``<phase>_theirs`` (a set piece whose side we cannot tell counts as theirs)."""
    if game.phase is GamePhase.RUNNING:
        return RUNNING
    if game.phase in _SIDED:
        return f"{game.phase.value}_{'ours' if game.side is Side.US else 'theirs'}"
    return str(game.phase.value)


def _mission(me: Me) -> bool:
    """φ*: we scored (our score went up since the previous tick). The game controller sends the new score with
    its STOP, so this is seen on the first tick of STOP: the robots brake for that tick (no EA: the mission is
    done) and then play STOP's ordering."""
    return me.context.scored


class OrderedTeam:
    """A :class:`~robostack.soccer.team.Team` whose policy is nothing but the orderings of an ordering file.

    Args:
        ordering: the ordering file (the team file's ``ordering`` key); the shipped paper.toml by default.

    Raises:
        ConfigError: the file is missing or malformed, names an EA this team does not know (the error names the
            file, the key and the name), or lacks an ordering for some game phase.
    """

    def __init__(self, ordering: str | Path = PAPER_ORDERING) -> None:
        order, phases = load_phase_orderings(ordering)
        self._build(str(ordering), order, phases)

    @classmethod
    def from_orderings(
        cls, order: Sequence[str], phases: Mapping[str, Sequence[str]], source: str
    ) -> OrderedTeam:
        """The team of an ordering file's contents, given as ``order`` and the ``[phases]`` tables (a
        recording's ``/config`` holds them): checked as the file is, ``source`` names them in an error."""
        team = cls.__new__(cls)
        team._build(source, tuple(order), {key: tuple(names) for key, names in phases.items()})
        return team

    def _build(self, source: str, order: tuple[str, ...], phases: Mapping[str, tuple[str, ...]]) -> None:
        known = available_actions()
        tables = {RUNNING: ("order", order)} | {
            key: (f"phases.{key}", names) for key, names in phases.items()
        }
        for key in phases:
            if key not in PHASE_KEYS:
                raise ConfigError(source, f"phases.{key}", f"only the phases {', '.join(PHASE_KEYS)}")
        for key in PHASE_KEYS:
            if key not in phases:
                raise ConfigError(source, f"phases.{key}", "an ordering for this game phase (none given)")
        for where, names in tables.values():
            for index, name in enumerate(names):
                if name not in known:
                    raise ConfigError(
                        source,
                        f"{where}[{index}]",
                        f"an EA this team knows ({', '.join(sorted(known))})",
                        name,
                    )
        self.source = source
        self.policies: dict[str, OrderedPolicy[Me, Command]] = {
            key: OrderedPolicy.from_ordering(known, names, _mission, name=f"{source} {where}")
            for key, (where, names) in tables.items()
        }
        self._since: dict[int, tuple[str | None, float]] = {}
        self._score: int | None = None

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        scored = self._score is not None and game.our_score > self._score
        self._score = game.our_score
        context = Context(world, game, scored=scored)
        key = phase_key(game)
        # In running play our goalkeeper plays an ordering of its own.
        keeper = context.keeper_id if key == RUNNING else None
        groups: dict[str, list[Me]] = defaultdict(list)
        for robot in context.ours:
            groups[KEEPER if robot.id == keeper else key].append(Me(context, robot))
        commands: list[Command] = []
        decisions: list[RobotDecision] = []
        nominated: set[int] = set()
        for group, states in groups.items():
            for me, command, decision in self._decide_group(self.policies[group], group, states, world.t):
                commands.append(command)
                decisions.append(decision)
                if key != RUNNING and decision.active in setpieces.TAKERS and game.side is Side.US:
                    nominated.add(me.id)
        order = sorted(range(len(commands)), key=lambda index: commands[index].robot_id)
        return TeamDecision(
            tuple(commands[index] for index in order),
            frozenset(nominated),
            tuple(decisions[index] for index in order),
        )

    def _decide_group(
        self, policy: OrderedPolicy[Me, Command], group: str, states: Sequence[Me], now: float
    ) -> list[tuple[Me, Command, RobotDecision]]:
        """Algorithm 1 for the robots that play one ordering: every robot's φ's, then its highest admissible EA.

        Row by row on Python lists: at 11 robots numpy's overhead per operation costs more than the rows'
        work (docs/decisions.md, "The order-based tick and the baseline's supports, cheaper")."""
        names = policy.names
        out = []
        for me, admissible_row in zip(states, policy.admissibility_rows(states), strict=True):
            in_mission = bool(policy.mission(me))
            column = MISSION if in_mission else highest_true(admissible_row)
            is_stuck = column is None  # a hole in the preconditions: the row is answered with a stop
            if column == MISSION or column is None:
                name, command, psi = None, Command.halt(me.id), None
            else:
                action = policy.actions[column]
                name, command, psi = action.name, action.control_law(me), bool(action.postcondition(me))
            previous = self._since.get(me.id)
            since = previous[1] if previous is not None and previous[0] == name else now
            self._since[me.id] = (name, since)
            handed_over = None
            if previous is not None and previous[0] is not None and previous[0] != name:
                left = policy.action(previous[0])  # None: not of this ordering (the game phase switched it)
                handed_over = None if left is None else bool(left.postcondition(me))
            admissible = tuple(compress(names, admissible_row))
            decision = RobotDecision(
                me.id,
                () if is_stuck or in_mission else admissible,
                name,
                now - since,
                psi,
                in_mission,
                group,
                handed_over,
            )
            out.append((me, command, decision))
        return out
