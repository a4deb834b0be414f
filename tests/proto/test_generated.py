"""The committed ``*_pb2`` code is what protoc makes from the committed ``.proto`` files."""

from __future__ import annotations

from pathlib import Path

import pytest

from tools.gen_protos import PROTO_DIR, generate, normalized, proto_sources


def test_every_proto_has_committed_code() -> None:
    for source in proto_sources():
        for suffix in ("_pb2.py", "_pb2.pyi"):
            assert (PROTO_DIR / f"{source.stem}{suffix}").is_file(), f"{source.name}: no committed {suffix}"


def test_regenerated_code_matches_the_committed_code(tmp_path: Path) -> None:
    generated = generate(tmp_path)
    assert len(generated) == 2 * len(proto_sources())
    for path in generated:
        committed = PROTO_DIR / path.name
        assert normalized(path.read_bytes()) == normalized(committed.read_bytes()), (
            f"{committed} is stale: run `python -m tools.gen_protos`"
        )


def test_normalized_masks_only_the_version_stamp() -> None:
    code = (PROTO_DIR / "ssl_vision_wrapper_pb2.py").read_bytes()
    masked = normalized(code)
    assert b"# Protobuf Python Version: <masked>" in masked
    assert b"_runtime_version.Domain.PUBLIC,\n    <masked>\n" in masked
    assert normalized(code.replace(b"SSL_WrapperPacket", b"SSL_WrapperPackeT")) != masked


@pytest.mark.parametrize(
    ("module", "name"),
    [
        ("ssl_vision_wrapper_pb2", "SSL_WrapperPacket"),
        ("ssl_vision_wrapper_legacy_pb2", "SSL_WrapperPacket"),
        ("ssl_vision_wrapper_tracked_pb2", "TrackerWrapperPacket"),
        ("ssl_gc_referee_message_pb2", "Referee"),
        ("ssl_simulation_robot_control_pb2", "RobotControl"),
        ("ssl_simulation_robot_feedback_pb2", "RobotControlResponse"),
        ("ssl_simulation_control_pb2", "SimulatorCommand"),
        ("ssl_simulation_config_pb2", "SimulatorConfig"),
        ("ssl_simulation_synchronous_pb2", "SimulationSyncRequest"),
    ],
)
def test_all_schemas_load_into_one_descriptor_pool(module: str, name: str) -> None:
    """The name clash of §0 (two sets of Vector2/RobotId) would fail right here at import."""
    import importlib

    generated = importlib.import_module(f"robostack.proto.{module}")
    assert getattr(generated, name).DESCRIPTOR.name == name
