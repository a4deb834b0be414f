"""The SSL wire's length unit and the magnitudes no SSL packet carries: one definition for every SSL codec.

SSL-Vision (raw and legacy geometry) and the game controller's Referee send lengths in millimetres; the stack
works in metres (shared/DESIGN.md §4), and the conversion happens only in the adapters, all with :data:`MM`.
The tracked-vision packets are already in metres but share the same plausibility limit :data:`ABSURD_M`.
"""

from __future__ import annotations

MM = 1000.0
"""Millimetres per metre: a wire length is ``metres * MM``, a length in the stack ``millimetres / MM``."""

ABSURD_M = 100.0
"""No SSL field is larger: a coordinate or length beyond ±100 m is garbage (``absurd_value``), not an outlier."""
