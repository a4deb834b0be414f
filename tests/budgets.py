"""One property, two budgets: a short run in the default suite (``make test``), a long one under ``-m slow``.

The default suite proves our code, and must stay well under five minutes on a shared 2-core machine, so a
heavy fuzz runs there on a few dozen cases: every ``make test`` still exercises the property. ``make
test-slow`` runs the same property on thousands, where a rare counterexample shows. One test function serves
both, parametrized by ``budget`` (ids ``quick`` and ``long``); a hypothesis property puts it in its settings:

    @budgets(quick=30, long=3000)
    def test_damage_is_never_accepted(budget: int) -> None:
        @settings(max_examples=budget)
        @given(any_frame)
        def damaged(frame: Frame) -> None: ...

        damaged()
"""

from __future__ import annotations

import pytest


def budgets(quick: int, long: int) -> pytest.MarkDecorator:
    """Parametrize the test's ``budget``: ``quick`` in the default suite, ``long`` marked ``slow``."""
    if not 0 < quick < long:
        raise ValueError(f"budgets: expected 0 < quick < long, got {quick}, {long}")
    return pytest.mark.parametrize(
        "budget", [pytest.param(quick, id="quick"), pytest.param(long, id="long", marks=pytest.mark.slow)]
    )
