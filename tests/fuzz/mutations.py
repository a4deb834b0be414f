"""Hostile input, reproducibly: seeded random bytes, truncations, bit flips, wrong-type and spliced datagrams.

Every fuzz test of an input path draws its datagrams from :func:`hostile`, so the suite's five kinds of damage
are the same everywhere, and a failure reproduces from its seed.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

KINDS = ("random", "truncated", "flipped", "wrong_type", "spliced")


def hostile(valid: Sequence[bytes], others: Sequence[bytes], count: int, seed: int) -> list[bytes]:
    """``count`` datagrams made from ``valid`` ones: each kind of damage in turn.

    ``others`` are valid datagrams of *other* schemas (a vision packet on the referee port): the wrong type.
    Random bytes are up to 300 long; a flip changes 1 to 8 bits; a splice joins the head of one datagram to
    the tail of another.
    """
    rng = np.random.default_rng(seed)
    out: list[bytes] = []
    for index in range(count):
        kind = KINDS[index % len(KINDS)]
        base = valid[int(rng.integers(len(valid)))]
        if kind == "random":
            out.append(rng.bytes(int(rng.integers(0, 300))))
        elif kind == "truncated":
            out.append(base[: int(rng.integers(0, max(len(base), 1)))])
        elif kind == "flipped":
            flipped = bytearray(base)
            for _ in range(int(rng.integers(1, 9)) if flipped else 0):
                bit = int(rng.integers(len(flipped) * 8))
                flipped[bit // 8] ^= 1 << (bit % 8)
            out.append(bytes(flipped))
        elif kind == "wrong_type":
            out.append(others[int(rng.integers(len(others)))] if others else rng.bytes(20))
        else:
            tail = valid[int(rng.integers(len(valid)))]
            out.append(
                base[: int(rng.integers(0, len(base) + 1))] + tail[int(rng.integers(0, len(tail) + 1)) :]
            )
    return out
