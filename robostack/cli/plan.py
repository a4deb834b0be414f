"""``robostack plan``: merge plans into orderings (the paper's Fig. 3) and check Theorem 1's hypothesis."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from robostack.cli._common import Parser, print_json
from robostack.core.errors import ConfigError
from robostack.core.planfile import load_ordering, load_p_hat, load_plans
from robostack.core.plans import MAX_ORDERINGS, MergeLimitError, check, enumerate_merges, rank_merges

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "merge plans into orderings (Fig. 3) and check Theorem 1"


def _merge(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if args.top is not None and args.top < 1:
        parser.error(f"--top: expected a number of orderings >= 1, got {args.top}")
    if args.max < 1:
        raise ConfigError("--max", "", "a number of orderings >= 1", args.max)
    plans = load_plans(args.plans)
    try:
        orderings = enumerate_merges(plans.plans, limit=args.max)
    except MergeLimitError as error:
        raise ConfigError(
            args.plans, "", f"plans whose merge stays within --max {args.max} ({error}; raise --max to go on)"
        ) from None
    result: dict[str, object] = {"count": len(orderings)}
    rates: list[float] | None = None
    if args.p_file:
        scored = rank_merges(orderings, load_p_hat(args.p_file, plans.actions))
        orderings = [order for _, order in scored]
        rates = [rate for rate, _ in scored]
    shown = orderings[: args.top] if args.top else orderings
    result["orderings"] = [list(order) for order in shown]
    if rates is not None:
        result["r"] = rates[: len(shown)]
        result["best"] = list(orderings[0])
        result["best_r"] = rates[0]
    if args.json:
        print_json(result)
        return 0
    print(f"{len(orderings)} distinct orderings from {len(plans.plans)} plans (each lowest priority first)")
    for index, order in enumerate(shown):
        # r is near 1 for good merges: 1 − r tells them apart where r's leading digits are all nines
        rate = f"  r = {rates[index]:.10g} (1 − r = {1.0 - rates[index]:.3g})" if rates is not None else ""
        print(f"{index + 1:>4}. {' < '.join(order)}{rate}")
    if len(shown) < len(orderings):
        print(f"      ... {len(orderings) - len(shown)} more (--top)")
    return 0


def _check(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    ordering = load_ordering(args.ordering)
    plans = load_plans(args.plans)
    # A name the plans file never mentions is a typo, not an EA whose ψ implies nothing: the user's mistake.
    named = plans.actions | set(plans.implies) | {name for names in plans.implies.values() for name in names}
    known = sorted(named - {plans.mission})
    for index, name in enumerate(ordering):
        if name not in known:
            raise ConfigError(
                args.ordering, f"order[{index}]", f"an EA {args.plans} names ({', '.join(known)})", name
            )
    result = check(ordering, plans)
    if args.json:
        print_json(
            {
                "ok": result.ok,
                "violations": [{"action": v.action, "reason": v.reason} for v in result.violations],
            }
        )
    elif result.ok:
        print(f"{args.ordering}: Theorem 1's hypothesis holds for all {len(ordering)} EAs")
    else:
        print(f"{args.ordering}: Theorem 1's hypothesis fails for {len(result.violations)} EAs")
        for violation in result.violations:
            print(f"  {violation.action}: {violation.reason}")
    return 0 if result.ok else 1


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    merge = commands.add_parser("merge", help="every distinct ordering some merge of the plans yields")
    merge.add_argument("plans", metavar="PLANS.toml", help="mission, [plans] and optional [implies]")
    merge.add_argument("--p-file", metavar="PHAT.toml", help="p̂ per EA: rank the orderings by r, best first")
    merge.add_argument("--top", type=int, help="list only the first K orderings")
    merge.add_argument(
        "--max",
        type=int,
        default=MAX_ORDERINGS,
        help=f"refuse plans that merge into more distinct orderings than this (default {MAX_ORDERINGS})",
    )
    merge.add_argument("--json", action="store_true", help="print JSON instead of text")
    merge.set_defaults(run=_merge, parser=merge)

    verify = commands.add_parser("check", help="does an ordering satisfy Theorem 1's hypothesis?")
    verify.add_argument("ordering", metavar="ORDER.toml", help="order = [EA names], lowest priority first")
    verify.add_argument("--plans", metavar="PLANS.toml", required=True, help="what the plans say ψ implies")
    verify.add_argument("--json", action="store_true", help="print JSON instead of text")
    verify.set_defaults(run=_check, parser=verify)

    args = parser.parse_args(argv)
    code: int = args.run(args, args.parser)
    return code
