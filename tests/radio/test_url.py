"""open_link URLs: what opens, and the one-line errors for what does not."""

from __future__ import annotations

import pytest

from robostack.errors import ConfigError
from robostack.radio import LinkError, open_link
from robostack.radio.can_link import CanLink
from robostack.radio.serial_link import SerialLink
from tests.radio.conftest import FakeClock


@pytest.mark.parametrize(
    ("url", "key"),
    [
        ("foo://x", "scheme"),
        ("loop://?baud=fast", "baud"),
        ("loop://?baud=-3", "baud"),
        ("serial://", "path"),
        ("/dev/ttyUSB0?parity=N", "parity"),
        ("can://", "interface"),
        ("can://nosuchbus/ch0", "interface"),
        ("can://virtual", "channel"),
        ("", ""),
    ],
)
def test_bad_urls_are_config_errors_naming_the_part(url: str, key: str, clock: FakeClock) -> None:
    with pytest.raises(ConfigError) as caught:
        open_link(url, clock=clock)
    assert caught.value.key == key
    assert "\n" not in str(caught.value)


def test_a_missing_device_is_a_link_error(clock: FakeClock) -> None:
    with pytest.raises(LinkError, match="/dev/robostack-no-such-port"):
        open_link("serial:///dev/robostack-no-such-port?baud=115200", clock=clock)
    assert issubclass(LinkError, ConnectionError)


def test_backends_by_scheme(clock: FakeClock) -> None:
    with open_link("loop://?baud=115200", clock=clock) as serial_link:
        assert isinstance(serial_link, SerialLink)
    with open_link("can://virtual/robostack-url-test", clock=clock) as can_link:
        assert isinstance(can_link, CanLink)
