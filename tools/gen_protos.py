"""Regenerate the committed SSL protobuf code: ``python -m tools.gen_protos [--out DIR]``.

protoc runs from the repository root with ``-I .`` so that the generated modules import each other as
``robostack.proto.<name>_pb2`` (a package-relative layout needs no ``sys.path`` tricks). The test in
tests/proto regenerates into a temporary folder and compares with the committed files; ``normalized`` masks
the protobuf version that protoc stamps into each ``_pb2.py``, so a newer grpcio-tools does not fail the
comparison while any change of schema still does. The simulation-protocol schemas import
``google/protobuf/any.proto``: the well-known types ship inside grpc_tools, whose folder is added to ``-I``.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROTO_DIR = ROOT / "robostack" / "proto"

_VERSION_COMMENT = re.compile(rb"^# Protobuf Python Version: .*$", re.MULTILINE)
_VERSION_CHECK = re.compile(rb"(_runtime_version\.Domain\.PUBLIC,\n)\s*\d+,\n\s*\d+,\n\s*\d+,\n\s*'[^']*',\n")


def proto_sources() -> list[Path]:
    return sorted(PROTO_DIR.glob("*.proto"))


def generate(out: Path) -> list[Path]:
    """Run protoc on every ``.proto`` of robostack/proto, writing ``*_pb2.py`` and ``*_pb2.pyi`` under ``out``."""
    from grpc_tools import protoc  # type: ignore[import-untyped]  # no stubs; dev-only tool

    sources = [str(path.relative_to(ROOT)) for path in proto_sources()]
    well_known = Path(protoc.__file__).resolve().parent / "_proto"  # google/protobuf/*.proto
    # protoc resolves -I and the sources against the working directory; pass absolute paths instead.
    args = ["protoc", f"-I{ROOT}", f"-I{well_known}", f"--python_out={out}", f"--pyi_out={out}"]
    args += [str(ROOT / source) for source in sources]
    code = protoc.main(args)
    if code != 0:
        raise RuntimeError(f"protoc failed with exit code {code}")
    return sorted((out / "robostack" / "proto").glob("*_pb2.py*"))


def normalized(text: bytes) -> bytes:
    """The generated code with protoc's version stamp masked."""
    text = _VERSION_COMMENT.sub(b"# Protobuf Python Version: <masked>", text)
    return _VERSION_CHECK.sub(rb"\1    <masked>\n", text)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.gen_protos", description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT, help="output root (default: the repository)")
    args = parser.parse_args(argv)
    for path in generate(args.out.resolve()):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
