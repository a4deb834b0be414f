"""Section 4: P̂, r, ρ, Theorem 1's bounds, against independent references (numpy, mpmath, matrix powers)."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from robostack.core import analysis

probabilities = st.floats(0.01, 1.0, exclude_min=False)
chains = st.lists(probabilities, min_size=1, max_size=30)


def test_progress_matrix_layout() -> None:
    matrix = analysis.progress_matrix([0.9, 0.8, 0.7])
    np.testing.assert_allclose(matrix, [[0.1, 0.2, 0.3], [0.9, 0.0, 0.0], [0.0, 0.8, 0.0]], rtol=1e-15)
    # Columns are where a state goes: they sum to 1, except the last, which loses p̂_L to the mission.
    assert matrix.sum(axis=0).tolist() == pytest.approx([1.0, 1.0, 0.3])


def _mp_rate(p: list[float]) -> mpmath.mpf:
    """The Perron root from the characteristic polynomial at 50 digits, independent of our solver."""
    with mpmath.workdps(50):
        weights, reached = [], mpmath.mpf(1)
        for value in p:
            weights.append((1 - mpmath.mpf(value)) * reached)
            reached *= mpmath.mpf(value)
        # r^L - a_1 r^{L-1} - ... - a_L = 0, coefficients from the constant term up
        coefficients = [-a for a in reversed(weights)] + [1]
        roots = mpmath.polyroots(coefficients, maxsteps=400, extraprec=400, asc=True)
        return max(
            (root for root in roots if abs(mpmath.im(root)) < mpmath.mpf(10) ** -30), key=mpmath.re
        ).real


# The 50-digit reference (mpmath's polyroots) costs seconds on the long chains, so those run under ``-m slow``;
# the short ones keep the property in every ``make test``, and the float-resolution case right below stays too.
SLOW = pytest.mark.slow


@pytest.mark.parametrize(
    "p",
    [
        pytest.param([0.5], id="one"),
        pytest.param([0.9, 0.8, 0.7], id="three"),
        pytest.param([0.95, 0.7, 0.8, 0.7, 0.6, 0.7, 0.95, 0.7, 0.5], id="paper"),
        pytest.param([0.02] * 30, id="r-near-one", marks=SLOW),
        pytest.param([0.999999] * 30, id="r-tiny", marks=SLOW),
        pytest.param([0.3, 0.999, 0.01, 1.0, 0.5] * 6, id="mixed", marks=SLOW),
        pytest.param(
            [1.0] * 3 + [0.5] * 6 + [0.25] * 5 + [0.125] * 3 + [0.0625, 0.03125] + [0.015625] * 3,
            id="certain-head",
            marks=SLOW,
        ),
        pytest.param(  # q_L ≈ 1e-22: 1 - q_L rounds to 1
            [
                1.0,
                1.0,
                *[0.5] * 6,
                0.75,
                0.25,
                *[0.125] * 4,
                0.0625,
                0.01171875,
                0.0625,
                0.015625,
                0.015625,
                0.01,
            ],
            id="mission-unlikely",
            marks=SLOW,
        ),
    ],
)
def test_rate_matches_fifty_digit_reference_to_1e_9(p: list[float]) -> None:
    reference = _mp_rate(p)
    assert analysis.rate(p) == pytest.approx(float(reference), rel=1e-9)
    # and 1 - r too, which is all that is left of r when the mission is unlikely
    assert -math.expm1(analysis.log_rate(p)) == pytest.approx(float(1 - reference), rel=1e-9)


def test_sortedness_survives_r_within_float_resolution_of_one() -> None:
    # Leading certain EAs give ρ_2 = r ρ_1 with r = 1 - 3e-17: equal in float64, yet strictly smaller.
    p = [1.0] * 3 + [0.5] * 6 + [0.25] * 5 + [0.125] * 3 + [0.0625, 0.03125] + [0.015625] * 3
    assert analysis.rate(p) == 1.0
    assert analysis.is_sorted(p)
    assert analysis.perron_gaps(p)[0] == pytest.approx(float(1 - _mp_rate(p)), rel=1e-9)


@settings(max_examples=60)
@given(chains)
def test_rate_is_the_largest_eigenvalue(p: list[float]) -> None:
    r = analysis.rate(p)
    eigenvalues = np.linalg.eigvals(analysis.progress_matrix(p))
    assert r == pytest.approx(float(np.max(np.abs(eigenvalues))), rel=1e-6, abs=1e-6)


@given(chains)
def test_perron_vector_is_a_sorted_left_eigenvector(p: list[float]) -> None:
    r = analysis.rate(p)
    rho = analysis.perron_vector(p)
    if r > 0.0:
        assert rho @ analysis.progress_matrix(p) == pytest.approx(r * rho, rel=1e-9, abs=1e-12)
    assert rho[0] == 1.0
    assert np.all(np.diff(rho) <= 0.0)
    # strictly decreasing unless a final run of certain EAs (p̂ = 1) zeroes two or more entries of ρ
    certain_tail = len(p) - len("".join("1" if v == 1.0 else "0" for v in p).rstrip("1"))
    assert analysis.is_sorted(p) == (min(certain_tail, len(p) - 1) <= 1)


@given(chains)
def test_bound_constant_closed_form(p: list[float]) -> None:
    if p[-1] < 1.0:
        expected = analysis.rate(p) / (1.0 - p[-1])
    else:  # ρ_L = 0 makes C infinite, except for one certain EA: then ρ = (1,) and C r^k is exact
        expected = 1.0 if len(p) == 1 else math.inf
    assert analysis.bound_constant(p) == pytest.approx(expected, rel=1e-9)


@given(chains, st.integers(0, 200))
@example([1.0, 0.99999, 0.99999], 195)  # r^k below the normal doubles: the bound must not round to 0 under it
def test_finite_bound_dominates_the_exact_worst_case(p: list[float], k: int) -> None:
    theta = 1.5
    exact = analysis.worst_case_survival(p, k)
    # at t = k Θ_M exactly k symbols have elapsed, and at any t in between at least ⌊t/Θ_M⌋
    for t in (k * theta, k * theta + 0.7 * theta):
        assert analysis.finite_bound(p, theta, t) >= exact * (1 - 1e-12)


@given(chains, st.integers(0, 60))
def test_worst_case_survival_is_the_matrix_power(p: list[float], k: int) -> None:
    start = np.zeros(len(p))
    start[0] = 1.0
    expected = np.linalg.matrix_power(analysis.progress_matrix(p), k) @ start
    assert analysis.worst_case_survival(p, k) == pytest.approx(float(expected.sum()), rel=1e-9, abs=1e-300)


def test_the_bound_is_tight_for_one_action() -> None:
    # One EA: survival after k symbols is exactly (1 - p)^k = C r^k with C = 1.
    for k in range(10):
        assert analysis.finite_bound([0.3], 2.0, 2.0 * k) == pytest.approx(0.7**k)
        assert analysis.worst_case_survival([0.3], k) == pytest.approx(0.7**k)


@settings(max_examples=40)
@given(st.lists(st.floats(0.01, 1.0), min_size=1, max_size=12))
def test_expected_symbols_matches_the_fundamental_matrix(p: list[float]) -> None:
    # 1ᵀ (I - P̂)^{-1} e_1 at 40 digits, P̂ built from p in mpmath: (I - P̂) is ill-conditioned when the
    # mission is unlikely, so even rounding 1 - p̂ to a float would move the answer by 1e-9.
    with mpmath.workdps(40):
        chain = mpmath.zeros(len(p))
        for j, value in enumerate(p):
            chain[0, j] += 1 - mpmath.mpf(value)
            if j + 1 < len(p):
                chain[j + 1, j] += mpmath.mpf(value)
        matrix = mpmath.eye(len(p)) - chain
        start = mpmath.matrix([1] + [0] * (len(p) - 1))
        visits = mpmath.lu_solve(matrix, start)
        expected = float(sum(visits))
    assert analysis.expected_symbols(p) == pytest.approx(expected, rel=1e-9)


def test_asymptotic_bound_is_the_papers_formula() -> None:
    p, theta = [0.9, 0.8, 0.7], [2.0, 1.0, 1.5]
    assert analysis.asymptotic_bound(p, theta, 60.0) == pytest.approx(analysis.rate(p) ** 30.0)
    assert analysis.theta_max(theta, 3) == 2.0


def test_all_certain_actions_give_rate_zero_and_a_trivial_finite_bound() -> None:
    assert analysis.rate([1.0, 1.0]) == 0.0
    assert analysis.finite_bound([1.0, 1.0], 1.0, 5.0) == 1.0
    assert analysis.expected_symbols([1.0, 1.0]) == 2.0


def test_inputs_are_validated() -> None:
    with pytest.raises(ValueError, match=r"p\[1\]"):
        analysis.rate([0.5, 0.0])
    with pytest.raises(ValueError, match="at least one"):
        analysis.rate([])
    with pytest.raises(ValueError, match="theta: expected 1 or 2"):
        analysis.finite_bound([0.5, 0.5], [1.0, 1.0, 1.0], 1.0)
    with pytest.raises(ValueError, match="t: expected a finite time"):
        analysis.finite_bound([0.5], 1.0, -1.0)
    with pytest.raises(ValueError, match="k: expected"):
        analysis.worst_case_survival([0.5], -1)


def test_simulation_is_seeded_and_agrees_with_the_chain() -> None:
    p, theta = [0.9, 0.6, 0.8], [1.0, 2.0, 0.5]
    first = analysis.simulate_chain(p, theta, trials=20_000, seed=3)
    again = analysis.simulate_chain(p, theta, trials=20_000, seed=3)
    assert np.array_equal(first.times, again.times)
    assert first.censored == 0
    expected = analysis.expected_symbols(p)
    spread = first.symbols.std() / math.sqrt(first.symbols.size)
    assert abs(first.symbols.mean() - expected) < 5 * spread
    for k in (1, 3, 6, 12):
        measured = float(np.mean(first.symbols > k))
        exact = analysis.worst_case_survival(p, k)
        assert abs(measured - exact) < 5 * math.sqrt(exact * (1 - exact) / 20_000) + 1e-4
        t = k * 2.0
        assert first.survival(t) <= analysis.finite_bound(p, theta, t) + 5 * math.sqrt(0.25 / 20_000)


def test_simulation_censors_runs_that_never_end() -> None:
    sample = analysis.simulate_chain([0.01] * 5, 1.0, trials=50, seed=0, max_symbols=10)
    assert sample.censored == 50
    assert math.isinf(sample.times.max())
    assert sample.survival(1e9) == 1.0


def test_coding_complexity_numbers_of_the_paper() -> None:
    assert analysis.order_based_bits(9) == pytest.approx(math.log2(math.factorial(9)))
    assert analysis.order_based_bits(9) == pytest.approx(18.47, abs=0.005)
    assert analysis.order_based_upper_bits(9) == pytest.approx(9 * math.log2(9))
    assert analysis.conventional_log2_bits(9, 100) == pytest.approx(100 + math.log2(math.log2(9)))
    assert analysis.conventional_log2_bits(1, 100) == -math.inf
    assert analysis.order_based_bits(1) == 0.0


@given(st.integers(1, 500))
def test_splitting_adds_log2_l_plus_one(actions: int) -> None:
    gained = analysis.order_based_bits(actions + 1) - analysis.order_based_bits(actions)
    assert gained == pytest.approx(analysis.split_increment_bits(actions), rel=1e-9)
    assert analysis.order_based_bits(actions) <= analysis.order_based_upper_bits(actions) + 1e-9


def test_a_censored_simulation_says_up_to_when_its_survival_is_measured() -> None:
    """A run cut at ``max_symbols`` is known not done up to its cut, not after: past the earliest cut the
    share of runs not done is biased up (they count as never done), so it is not a measurement there."""
    sample = analysis.simulate_chain([0.5], 1.0, trials=2000, seed=1, max_symbols=2)
    assert sample.censored > 0 and sample.measured_until == 2.0
    assert analysis.simulate_chain([0.9], 1.0, trials=100, seed=1).measured_until == math.inf
