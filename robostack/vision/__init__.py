"""SSL-Vision input: wire format, receivers, multi-camera merge, tracking, SSL log files."""
