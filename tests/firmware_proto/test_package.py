"""firmware_proto stands alone (stdlib only, no robostack), and its command-line filter works as documented."""

from __future__ import annotations

import json
import subprocess
import sys

from hypothesis import given

from firmware_proto import jsonio
from firmware_proto.frames import Frame
from tests.firmware_proto.strategies import frames as any_frame

STDLIB_ONLY = """
import sys
import firmware_proto, firmware_proto.__main__
from firmware_proto import can_mapping, cobs, fields, frames, jsonio, records, stream
banned = [name for name in sys.modules if name.split(".")[0] in {"robostack", "serial", "can", "numpy", "sim"}]
print(banned)
"""


def test_firmware_proto_imports_nothing_of_robostack_nor_any_third_party() -> None:
    done = subprocess.run(
        [sys.executable, "-c", STDLIB_ONLY], capture_output=True, text=True, check=True, timeout=60
    )
    assert done.stdout.strip() == "[]"


def test_python_filter_round_trips_through_its_own_command_line() -> None:
    line = '{"seq": 9, "commands": [{"robot_id": 2, "vx": -1.5, "kick": "chip", "kick_speed": 3.25}]}'
    run = [sys.executable, "-m", "firmware_proto"]
    hex_line = subprocess.run(
        [*run, "encode"], input=line + "\n", capture_output=True, text=True, check=True
    ).stdout
    decoded = subprocess.run(
        [*run, "decode"], input=hex_line, capture_output=True, text=True, check=True
    ).stdout
    frame = json.loads(decoded)
    assert (
        frame["seq"] == 9
        and frame["commands"][0]["kick_speed"] == 3.25
        and frame["commands"][0]["vx"] == -1.5
    )
    usage = subprocess.run([*run, "bogus"], capture_output=True, text=True, check=False)
    assert usage.returncode == 2 and "usage" in usage.stderr


@given(any_frame)
def test_json_form_round_trips(frame: Frame) -> None:
    decoded = frame.unpack(frame.pack())
    document = jsonio.to_json(decoded)
    assert jsonio.loads(jsonio.dumps(document)) == decoded
    assert jsonio.from_json(json.loads(json.dumps(document))).pack() == frame.pack()
