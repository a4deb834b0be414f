"""Section 4 of the paper: the worst-case progress chain P̂, its rate r, and Theorem 1's bounds.

Number the EAs of an ordering 1..L, lowest priority first, with minimum success probabilities p̂_1..p̂_L.
The proof compares the run, symbol by symbol (``robostack.core.symbols``), with the worst-case chain P̂: from
state j it progresses to j+1 with probability p̂_j (from L: the mission) and falls back to state 1 otherwise.
As a column-stochastic, sub-stochastic matrix (π(k+1) = P̂ π(k), π over the not-yet-done states)::

    P̂[0, j]   = 1 - p̂_{j+1}      first row: fall back to the lowest EA
    P̂[j+1, j] = p̂_{j+1}          sub-diagonal: progress

**Rate r.** Its Perron root. A pass that starts at state 1 fails at state j with probability
a_j = (1 - p̂_j) q_{j-1}, where q_j = p̂_1 ⋯ p̂_j, so r is the unique positive root of the renewal equation
Σ_j a_j r^{-j} = 1 (the characteristic polynomial of P̂ divided by r^L). The left side decreases in r and equals
1 - q_L < 1 at r = 1, so 0 < r < 1. ``rate`` solves it by Newton's method in u = log r on the log-sum-exp of the
terms, which is convex and decreasing: started left of the root the iterates climb to it monotonically, with no
overflow for L up to hundreds and relative accuracy near machine precision (eigenvalue routines lose digits on
this companion-like matrix when r is small).

**Perron vector ρ** (left: ρᵀ P̂ = r ρᵀ), scaled so ρ_1 = 1. Its components satisfy ρ_L = (1 - p̂_L) / r and
ρ_j = ((1 - p̂_j) + p̂_j ρ_{j+1}) / r, a backward recursion of positive terms. *Sortedness* (ρ strictly
decreasing) is what lets the real process, which progresses at least as surely as P̂ and may jump further up,
be dominated by the chain. It holds whenever p̂_L < 1 (so r < 1 and every ρ_j > 0): from
ρ_{j+1} = (r ρ_j - (1 - p̂_j)) / p̂_j, ρ_{j+1} < ρ_j ⇔ ρ_j (r - p̂_j) < 1 - p̂_j, true for 0 < ρ_j ≤ 1 because
either p̂_j ≥ r, or (1 - p̂_j)/(r - p̂_j) > 1; by induction from ρ_1 = 1. When p̂_L = 1 the tail of ρ belonging
to the final run of certain EAs is 0: ρ is then only non-increasing, which still suffices for the domination.
``is_sorted`` checks strictness numerically all the same.

**Finite bound.** Progressivity and sortedness give ρᵀπ(k+1) ≤ r ρᵀπ(k), hence ρᵀπ(k) ≤ r^k ρᵀπ(0) ≤ r^k max ρ
for a start distribution π(0). Since ρ_j ≥ min ρ for every j, the probability of not being done after k symbols
is 1ᵀπ(k) ≤ ρᵀπ(k) / min ρ ≤ C r^k with C = max ρ / min ρ = ρ_1/ρ_L = r / (1 - p̂_L). Every symbol lasts at most
Θ_M = max Θ_i, so by time t at least ⌊t / Θ_M⌋ symbols have ended, and

    P(mission not reached by t) ≤ min(1, C r^⌊t/Θ_M⌋)        for every t ≥ 0, not only as t → ∞.

The paper states the asymptotic form r^(t/Θ_M) (``asymptotic_bound``). If p̂_L = 1 then ρ_L = 0 and C = ∞: the
finite bound is the trivial 1 (the chain is then reducible; the asymptotic rate still applies).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from robostack.core.action import check_duration, check_probability

_SMALLEST_NORMAL = 2.2250738585072014e-308  # sys.float_info.min

FloatArray = npt.NDArray[np.float64]
Thetas = float | Sequence[float]


def _probabilities(p: Sequence[float]) -> list[float]:
    if len(p) == 0:
        raise ValueError("p: expected at least one p̂")
    return [check_probability(value, f"p[{i}]") for i, value in enumerate(p)]


def theta_max(theta: Thetas, length: int) -> float:
    """Θ_M: one Θ for all EAs, or the largest of one Θ per EA (checked against ``length``)."""
    if isinstance(theta, int | float):
        return check_duration(theta, "theta")
    if len(theta) != length:
        raise ValueError(f"theta: expected 1 or {length} nominal durations (one per p̂), got {len(theta)}")
    return max(check_duration(value, f"theta[{i}]") for i, value in enumerate(theta))


def progress_matrix(p: Sequence[float]) -> FloatArray:
    """P̂: first row 1 - p̂_i, sub-diagonal p̂_1 … p̂_{L-1} (column j: where state j+1 goes)."""
    probabilities = np.asarray(_probabilities(p))
    length = probabilities.size
    matrix = np.zeros((length, length))
    matrix[0, :] = 1.0 - probabilities
    matrix[np.arange(1, length), np.arange(length - 1)] += probabilities[:-1]
    return matrix


def failure_weights(p: Sequence[float]) -> list[float]:
    """a_j = (1 - p̂_j) p̂_1 ⋯ p̂_{j-1}: the probability that one pass from state 1 falls back at state j."""
    weights, reached = [], 1.0
    for value in _probabilities(p):
        weights.append((1.0 - value) * reached)
        reached *= value
    return weights


def rate(p: Sequence[float]) -> float:
    """r, the Perron root of P̂: the unique positive root of Σ_j a_j r^{-j} = 1 (0 if every p̂ is 1)."""
    return math.exp(log_rate(p))


def log_rate(p: Sequence[float]) -> float:
    """log r, accurate to a few ulps even when r is within 1e-17 of 1 (-∞ if every p̂ is 1).

    ``1 - r`` is then ``-math.expm1(log_rate(p))`` without the cancellation of ``1 - rate(p)``.
    """
    terms = [(math.log(a), j) for j, a in enumerate(failure_weights(p), start=1) if a > 0.0]
    if not terms:
        return -math.inf  # every p̂ is 1: P̂ is nilpotent, the mission is reached after exactly L symbols

    def f_and_slope(u: float) -> tuple[float, float]:
        exponents = [log_a - j * u for log_a, j in terms]
        top = max(exponents)
        weights = [math.exp(e - top) for e in exponents]
        total = math.fsum(weights)
        slope = -math.fsum(j * w for (_, j), w in zip(terms, weights, strict=True)) / total
        return top + math.log(total), slope

    # Left of the root: one term alone already reaches 1 there (a_j r^{-j} >= 1 for r <= a_j^{1/j}).
    u = max(log_a / j for log_a, j in terms)
    for _ in range(200):
        value, slope = f_and_slope(u)
        step = value / slope
        u -= step
        if abs(step) <= 4e-16 * abs(u) or abs(step) < 1e-300:
            break
    if u > -0.5:
        u = _polish_near_one(p, min(u, 0.0))
    return min(u, 0.0)


def _polish_near_one(p: Sequence[float], u: float) -> float:
    """Newton on H(u) = Σ_j a_j (e^{-j u} - 1) - q_L, the renewal equation less its value at r = 1.

    When the mission is unlikely (q_L = p̂_1 ⋯ p̂_L below 1e-16), Σ a_j = 1 - q_L rounds to 1 and the
    log-sum-exp cannot tell r from 1. H keeps q_L explicitly and uses expm1, so 1 - r comes out to full
    relative precision; H is convex and decreasing like the log form, so Newton converges from either side.
    """
    weights = failure_weights(p)
    success = math.prod(p)
    for _ in range(100):
        value = math.fsum(a * math.expm1(-j * u) for j, a in enumerate(weights, start=1) if a > 0.0) - success
        slope = -math.fsum(j * a * math.exp(-j * u) for j, a in enumerate(weights, start=1) if a > 0.0)
        step = value / slope
        u -= step
        if abs(step) <= 4e-16 * abs(u) or abs(step) < 1e-300:
            break
    return u


def perron_vector(p: Sequence[float]) -> FloatArray:
    """ρ, the left Perron vector of P̂ (ρᵀ P̂ = r ρᵀ), scaled so that ρ_1 = 1."""
    probabilities = _probabilities(p)
    r = rate(probabilities)
    length = len(probabilities)
    rho = np.zeros(length)
    if r == 0.0:
        rho[0] = 1.0  # nilpotent P̂: ρᵀ P̂ = 0 forces every other component to 0
        return rho
    rho[-1] = (1.0 - probabilities[-1]) / r
    for j in range(length - 2, -1, -1):
        rho[j] = ((1.0 - probabilities[j]) + probabilities[j] * rho[j + 1]) / r
    scaled: FloatArray = rho / rho[0]
    return scaled


def perron_gaps(p: Sequence[float]) -> FloatArray:
    """ρ_j - ρ_{j+1} for j = 1 … L-1, computed so that the sign is right even when ρ_j rounds to ρ_{j+1}.

    From the recursion, ρ_j - ρ_{j+1} = ((1 - p̂_j)(1 - ρ_{j+1}) + (1 - r) ρ_{j+1}) / r: both terms are
    non-negative (ρ ≤ 1), and 1 - r comes from ``log_rate`` without cancellation. Subtracting the computed
    ρ's instead would read "not decreasing" whenever r is within float resolution of 1.
    """
    probabilities = np.asarray(_probabilities(p))
    rho = perron_vector(p)
    u = log_rate(p)
    if u == -math.inf:
        gaps: FloatArray = -np.diff(rho)
        return gaps
    r, deficit = math.exp(u), -math.expm1(u)
    after = rho[1:]
    gaps = ((1.0 - probabilities[:-1]) * np.maximum(0.0, 1.0 - after) + deficit * after) / r
    return gaps


def is_sorted(p: Sequence[float]) -> bool:
    """Sortedness: is ρ strictly decreasing? (True whenever p̂_L < 1; see the module docstring.)"""
    return bool(np.all(perron_gaps(p) > 0.0))


def bound_constant(p: Sequence[float]) -> float:
    """C = max ρ / min ρ of the finite bound; ∞ when p̂_L = 1 with L > 1 (then ρ_L = 0; for one EA ρ = (1) and C = 1)."""
    rho = perron_vector(p)
    smallest = float(rho.min())
    return math.inf if smallest <= 0.0 else float(rho.max()) / smallest


def asymptotic_bound(p: Sequence[float], theta: Thetas, t: float) -> float:
    """The paper's statement of Theorem 1: P(not done by t) ≲ r^(t/Θ_M) as t → ∞."""
    return float(rate(p) ** (_time(t) / theta_max(theta, len(p))))


def finite_bound(p: Sequence[float], theta: Thetas, t: float) -> float:
    """min(1, C r^⌊t/Θ_M⌋): a bound on P(not done by t) that holds for every t ≥ 0 (derived above)."""
    ratio = _time(t) / theta_max(theta, len(p))
    constant = bound_constant(p)
    if math.isinf(constant):
        return 1.0
    r = rate(p)
    if math.isinf(ratio):  # a tiny Θ_M: t / Θ_M overflows, and the bound is its limit r^∞
        return 0.0 if r < 1.0 else min(1.0, constant)
    symbols = math.floor(ratio)
    power = r**symbols
    if power < _SMALLEST_NORMAL and r > 0.0 and constant > 0.0:
        # r^k fell below the normal doubles (or to 0) while C r^k may not have: multiply in log space, so the
        # bound does not round below the exact survival it bounds (hypothesis: p = 1, 0.99999, 0.99999, k = 195).
        return min(1.0, math.exp(math.log(constant) + symbols * math.log(r)))
    return min(1.0, constant * power)


def expected_symbols(p: Sequence[float]) -> float:
    """Mean number of symbols until the mission for the P̂ chain started at state 1.

    Renewal argument: a pass visits state j with probability q_{j-1}; it succeeds with probability q_L; so
    E[symbols] = (q_0 + … + q_{L-1}) / q_L.
    """
    reached, visits = 1.0, []
    for value in _probabilities(p):
        visits.append(reached)
        reached *= value
    return math.fsum(visits) / reached


def worst_case_survival(p: Sequence[float], k: int) -> float:
    """Exact P(not done after k symbols) = 1ᵀ P̂^k e_1 for the chain started at state 1."""
    return float(worst_case_survival_curve(p, k)[k])


def worst_case_survival_curve(p: Sequence[float], k_max: int) -> FloatArray:
    """``[P(not done after k symbols) for k in 0..k_max]`` for the P̂ chain started at state 1."""
    if isinstance(k_max, bool) or not isinstance(k_max, int) or k_max < 0:
        raise ValueError(f"k: expected a whole number of symbols >= 0, got {k_max!r}")
    probabilities = np.asarray(_probabilities(p))
    state = np.zeros(probabilities.size)
    state[0] = 1.0
    curve = np.empty(k_max + 1)
    curve[0] = 1.0
    for k in range(1, k_max + 1):
        moved = state * probabilities
        fallen = float(np.dot(state, 1.0 - probabilities))
        state[1:] = moved[:-1]
        state[0] = fallen
        curve[k] = state.sum()
    return curve


@dataclass(frozen=True)
class ChainSample:
    """Monte-Carlo runs of the worst-case chain: time (s) and symbols until the mission, per trial.

    Trials still running after ``max_symbols`` are censored: their time is ∞ and they count as not done. That
    is known only up to the time each was cut at, so :meth:`survival` measures P(not done by t) only for
    ``t <= measured_until``, the earliest cut (∞ when nothing was censored); past it the share is biased up.
    """

    times: FloatArray
    symbols: npt.NDArray[np.int64]
    censored: int
    measured_until: float = math.inf

    def survival(self, t: float) -> float:
        """Measured P(not done by t) (biased up for ``t > measured_until``: see the class)."""
        return float(np.mean(self.times > t))


def simulate_chain(
    p: Sequence[float], theta: Thetas, trials: int, seed: int, max_symbols: int = 1_000_000
) -> ChainSample:
    """Run the P̂ chain ``trials`` times from state 1; each symbol of EA j lasts its full Θ_j.

    This is the tightness reference of the bound: every symbol takes the longest it may, and every failure
    falls back to the lowest EA. Seeded, so the same arguments give the same sample.
    """
    probabilities = np.asarray(_probabilities(p))
    length = probabilities.size
    theta_max(theta, length)  # validates
    durations = np.full(length, float(theta)) if isinstance(theta, int | float) else np.asarray(theta, float)
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials: expected a whole number >= 1, got {trials!r}")
    rng = np.random.default_rng(seed)
    state = np.zeros(trials, dtype=np.int64)
    times = np.zeros(trials)
    symbols = np.zeros(trials, dtype=np.int64)
    running = np.arange(trials)
    for _ in range(max_symbols):
        if running.size == 0:
            break
        here = state[running]
        times[running] += durations[here]
        symbols[running] += 1
        progressed = rng.random(running.size) < probabilities[here]
        state[running] = np.where(progressed, here + 1, 0)
        running = running[~(progressed & (here == length - 1))]
    measured_until = float(times[running].min()) if running.size else math.inf
    times[running] = math.inf
    return ChainSample(
        times=times, symbols=symbols, censored=int(running.size), measured_until=measured_until
    )


def _time(t: float) -> float:
    if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t) or t < 0.0:
        raise ValueError(f"t: expected a finite time >= 0 s, got {t!r}")
    return float(t)


# Coding complexity (Section 3): how many bits it takes to write a policy down.


def order_based_bits(actions: int) -> float:
    """log2 L!: bits to choose one ordering of L EAs (the paper's 9 EAs: ≈ 18.47 bits)."""
    return math.lgamma(_count(actions, "actions") + 1) / math.log(2.0)


def order_based_upper_bits(actions: int) -> float:
    """L log2 L, the simple upper bound of log2 L!."""
    count = _count(actions, "actions")
    return count * math.log2(count)


def conventional_log2_bits(actions: int, state_bits: int) -> float:
    """log2 of the conventional policy's 2^N₁ · log2 L bits (a table from every state to an EA).

    Given as a log2 because 2^N₁ overflows any float for realistic N₁. For L = 1 the table needs 0 bits and
    this is -∞.
    """
    count = _count(actions, "actions")
    bits = _count(state_bits, "state_bits", minimum=0)
    return -math.inf if count == 1 else bits + math.log2(math.log2(count))


def split_increment_bits(actions: int) -> float:
    """log2(L+1): what splitting one EA into two adds to log2 L!, the smallest step of richness."""
    return math.log2(_count(actions, "actions") + 1)


def _count(value: int, what: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ValueError(f"{what}: expected a whole number >= {minimum}, got {value!r}")
    return value
