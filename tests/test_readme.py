"""The README's "Serve the field to another team" runs as written: its shell blocks, on ports moved by one offset.

Each ``sh`` block of the section runs in bash in a temporary folder, with ``robostack`` and ``python`` the
interpreter running the tests, and every port it names (and the ports derived from them: the simulation
protocol's +1, +2) moved by one offset to free ones, so that a run never meets another on the machine.
"""

from __future__ import annotations

import ast
import os
import re
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
HEADING = "### Serve the field to another team"
PORTS = (20011, 30011, 10300, 10301, 10302, 10020)


def section_blocks(text: str, heading: str, language: str = "sh") -> list[str]:
    """The ``language`` code blocks under ``heading``, up to the next heading of its level or higher."""
    start = text.index(heading) + len(heading)
    end = min(
        (m.start() for m in re.finditer(r"^#{2,3} ", text[start:], re.MULTILINE)), default=len(text) - start
    )
    return re.findall(rf"```{language}\n(.*?)```", text[start : start + end], re.DOTALL)


def _free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        try:
            probe.bind(("127.0.0.1", port))
        except OSError:
            return False
        return True


def _offset() -> int:
    rng = np.random.default_rng()  # a port offset, not a result: any free one will do
    for _ in range(50):
        offset = int(rng.integers(20_000, 35_000))
        if all(_free(port + offset) for port in PORTS):
            return offset
    raise AssertionError("no free port offset found")


def run_block(block: str, folder: Path) -> subprocess.CompletedProcess[str]:
    offset = _offset()
    script = re.sub(
        r"\b(" + "|".join(map(str, PORTS)) + r")\b", lambda m: str(int(m.group(1)) + offset), block
    )
    script = re.sub(r"^robostack ", f"{sys.executable} -m robostack.cli ", script, flags=re.MULTILINE)
    script = re.sub(r"^python ", f"{sys.executable} ", script, flags=re.MULTILINE)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        ["bash", "-e", "-c", script],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
        timeout=90,
        check=False,
    )


def test_serving_the_field_to_another_team_runs_as_written(tmp_path: Path) -> None:
    drive, tournament = section_blocks((ROOT / "README.md").read_text(), HEADING)
    ran = run_block(drive, tmp_path)
    assert ran.returncode == 0, ran.stderr
    grsim, simproto = ran.stdout.strip().splitlines()
    assert "flat_kick" in grsim, ran.stdout  # it drove into the ball and kicked
    assert "refused: none" in simproto and "answered 0," not in simproto, ran.stdout
    ran = run_block(tournament, tmp_path)
    assert ran.returncode == 0, ran.stderr
    assert "its status: nothing" in ran.stdout, ran.stdout  # refused: it never drove
    summary = next(line for line in ran.stderr.splitlines() if "grSim commands:" in line and "in all" in line)
    assert "NOT_ADMITTED" in summary, ran.stderr


def test_stepping_the_simulator_runs_as_written(tmp_path: Path) -> None:
    """The sync section's server line and its Python client, on a free TCP port: the robot's detections come
    back after 50 steps."""
    text = (ROOT / "README.md").read_text()
    (server,) = section_blocks(text, "### Stepping the simulator")
    (client,) = section_blocks(text, "### Stepping the simulator", "python")
    with socket.socket() as probe:  # a free TCP port for the sync server, in place of the README's 10400
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    (tmp_path / "client.py").write_text(client.replace("10400", str(port)))
    script = server.replace("10400", str(port)) + "python client.py\nwait\n"
    script = re.sub(r"^robostack ", f"{sys.executable} -m robostack.cli ", script, flags=re.MULTILINE)
    script = re.sub(r"^python ", f"{sys.executable} ", script, flags=re.MULTILINE)
    ran = subprocess.run(
        ["bash", "-e", "-c", script],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=90,
        check=False,
    )
    assert ran.returncode == 0, ran.stderr
    seen = ast.literal_eval(ran.stdout.strip().splitlines()[-1])  # [(robot id, x mm), ...] of every camera
    assert any(robot_id == 1 for robot_id, _ in seen), ran.stdout  # the robot it drove, seen after the steps
