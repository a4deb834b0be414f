"""The context's batched pass-line test is the per-segment definition, to the bit, for every candidate at once."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.soccer.context import segments_clear

coordinate = st.floats(-6.0, 6.0)
point = st.tuples(coordinate, coordinate)


def by_segment(
    start: tuple[float, float], end: tuple[float, float], points: np.ndarray, radius: float
) -> bool:
    """The definition, one segment at a time (the context's test before it was batched)."""
    if len(points) == 0:
        return True
    a = np.array(start)
    d = np.array(end) - a
    length2 = float(d @ d)
    if length2 < 1e-12:
        return bool(np.all(np.hypot(*(points - a).T) > radius))
    s = np.clip(((points - a) @ d) / length2, 0.0, 1.0)
    nearest = a + s[:, None] * d
    return bool(np.all(np.hypot(*(points - nearest).T) > radius))


@settings(max_examples=200)
@given(point, st.lists(point, max_size=6), st.lists(point, max_size=11), st.floats(0.05, 1.0))
def test_segments_clear_is_the_definition(
    start: tuple[float, float],
    ends: list[tuple[float, float]],
    blockers: list[tuple[float, float]],
    radius: float,
) -> None:
    points = np.array(blockers, dtype=np.float64).reshape(-1, 2)
    assert segments_clear(start, ends, points, radius) == [
        by_segment(start, end, points, radius) for end in ends
    ]


def test_a_segment_of_no_length_is_its_start() -> None:
    points = np.array([[0.5, 0.0], [3.0, 0.0]])
    assert segments_clear((0.0, 0.0), [(0.0, 0.0), (3.0, 0.0)], points, 0.4) == [True, False]
    assert segments_clear((0.0, 0.0), [(0.0, 0.0)], points, 0.6) == [False]
    assert segments_clear((1.2, 0.0), [(1.2, 0.0)], points, 0.6) == [True]
