"""The radio link: robot commands out, telemetry in, over serial (pyserial URLs) or CAN (python-can).

``open_link(url, clock=...)`` is the whole interface the stack needs; the wire format is ``firmware_proto``.
"""
