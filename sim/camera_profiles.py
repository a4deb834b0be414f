"""How good the simulated cameras are: one frozen :class:`CameraProfile` per named quality, in SI units.

``realistic`` follows what SSL teams measure on a real field (a few millimetres of noise, about 35 ms from
exposure to datagram, a few percent of missed detections, now and then a reflection taken for a ball);
``harsh`` is a bad day (bad light, a camera running at another rate); ``ideal`` is the truth, late by a few
milliseconds only, for tests that must not see noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.errors import ConfigError


@dataclass(frozen=True, slots=True)
class CameraProfile:
    """One camera quality.

    Attributes:
        name: the profile's name (the key in :data:`PROFILES`).
        rate_hz: frames per second of every camera, unless ``rates_hz`` says otherwise.
        position_sigma: Gaussian noise on x and y of every detection, m.
        heading_sigma: Gaussian noise on robot orientation, rad.
        latency_s: capture → datagram leaves the vision computer, s (what the stack's receiver sees).
        processing_s: ``t_sent − t_capture`` written in the frame, s (at most ``latency_s``).
        drop_probability: each object in view is missed in a frame with this probability.
        false_ball_probability: each frame carries one invented ball blob with this probability.
        rates_hz: per-camera rates, cycled over the camera ids (empty: all at ``rate_hz``).
        confidence, false_ball_confidence: the confidences written for real and invented detections.
        overlap_m: how far each camera's view reaches past its tile's seam, m.
        camera_height_m: the cameras' height above the carpet (for the ball hidden by robots), m.
    """

    name: str
    rate_hz: float
    position_sigma: float
    heading_sigma: float
    latency_s: float
    processing_s: float
    drop_probability: float
    false_ball_probability: float
    rates_hz: tuple[float, ...] = ()
    confidence: float = 0.9
    false_ball_confidence: float = 0.3
    overlap_m: float = 0.5
    camera_height_m: float = 4.0

    def __post_init__(self) -> None:
        positive = {"rate_hz": self.rate_hz, "camera_height_m": self.camera_height_m}
        positive.update({f"rates_hz[{i}]": rate for i, rate in enumerate(self.rates_hz)})
        for key, value in positive.items():
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError("CameraProfile", key, "a finite number > 0", value)
        for key in ("position_sigma", "heading_sigma", "latency_s", "processing_s", "overlap_m"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError("CameraProfile", key, "a finite number >= 0", value)
        for key in ("drop_probability", "false_ball_probability", "confidence", "false_ball_confidence"):
            value = getattr(self, key)
            if not 0.0 <= value <= 1.0:
                raise ConfigError("CameraProfile", key, "a probability in [0, 1]", value)
        if self.processing_s > self.latency_s:
            raise ConfigError(
                "CameraProfile", "processing_s", f"at most latency_s {self.latency_s}", self.processing_s
            )

    def rate_of(self, camera: int) -> float:
        """Frames per second of camera ``camera``."""
        return self.rates_hz[camera % len(self.rates_hz)] if self.rates_hz else self.rate_hz


PROFILES: dict[str, CameraProfile] = {
    "ideal": CameraProfile("ideal", 75.0, 0.0, 0.0, 0.005, 0.004, 0.0, 0.0, confidence=1.0),
    "realistic": CameraProfile("realistic", 75.0, 0.003, 0.01, 0.035, 0.030, 0.05, 0.005),
    "harsh": CameraProfile(
        "harsh", 60.0, 0.010, 0.05, 0.060, 0.050, 0.20, 0.05, rates_hz=(60.0, 75.0, 100.0), confidence=0.7
    ),
}
"""The named profiles, as the runner's ``--camera`` option names them."""
