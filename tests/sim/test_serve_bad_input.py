"""``sim serve`` in-process: its sockets stay on 127.0.0.1, and garbage on a radio pty or on the simulation
ports is counted and summarised, every 10 s of sim time and once at close."""

from __future__ import annotations

import logging
import os
import socket

import pytest

from sim.runner import MATCHES, MatchOptions
from sim.serve import FieldServer
from tests.loopback import free_udp_port


def test_the_served_field_binds_loopback_and_summarises_garbage(caplog: pytest.LogCaptureFixture) -> None:
    options = MatchOptions(MATCHES["2v2"], duration_s=30.0, seed=1)
    caplog.set_level(logging.WARNING, logger="sim.serve")
    with FieldServer(
        options, vision_port=free_udp_port(), referee_port=free_udp_port(), simulation_port=0
    ) as server:
        # The conftest guard refuses a send from a wildcard-bound socket as well.
        assert server._sender.getsockname()[0] == "127.0.0.1" and server.simulation is not None
        pty = os.open(server.field.stations[next(iter(server.field.stations))].stack_url, os.O_WRONLY)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as client:
            client.bind(("127.0.0.1", 0))
            client.sendto(b"\xff\xff garbage", ("127.0.0.1", server.simulation.ports["control"]))
            try:
                for _ in range(5):
                    os.write(pty, b"\x05\x11\x22\x33\x00")  # a COBS frame whose CRC is wrong
                while server.time < 10.5:
                    server.step()
            finally:
                os.close(pty)
        periodic = [r.getMessage() for r in caplog.records if "in the last 10 s" in r.getMessage()]
        assert any(line.startswith("radio ") for line in periodic), periodic
        assert any(line.startswith("simulation protocol: 1 rejected") for line in periodic), periodic
        caplog.clear()
    final = [record.getMessage() for record in caplog.records if "rejected in all" in record.getMessage()]
    assert len(final) == 2, final  # one radio, one simulation protocol: a source with nothing says nothing
