"""How good the simulated cameras are: one frozen :class:`CameraProfile` per named quality, in SI units.

``realistic`` follows what SSL teams measure on a real field (a few millimetres of noise, about 35 ms from
exposure to datagram, a few percent of missed detections, now and then a reflection taken for a ball);
``harsh`` is a bad day (bad light, a camera running at another rate); ``ideal`` is the truth, late by a few
milliseconds only, for tests that must not see noise.
"""

from __future__ import annotations

from dataclasses import dataclass

from robostack.config import check, setting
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
    rate_hz: float = setting(above=0.0)
    position_sigma: float = setting(minimum=0.0)
    heading_sigma: float = setting(minimum=0.0)
    latency_s: float = setting(minimum=0.0)
    processing_s: float = setting(minimum=0.0)
    drop_probability: float = setting(minimum=0.0, maximum=1.0)
    false_ball_probability: float = setting(minimum=0.0, maximum=1.0)
    rates_hz: tuple[float, ...] = setting((), above=0.0)
    confidence: float = setting(0.9, minimum=0.0, maximum=1.0)
    false_ball_confidence: float = setting(0.3, minimum=0.0, maximum=1.0)
    overlap_m: float = setting(0.5, minimum=0.0)
    camera_height_m: float = setting(4.0, above=0.0)

    def __post_init__(self) -> None:
        check(self)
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
