"""The SSL wire schemas: ``.proto`` sources and the Python code protoc generated from them (committed).

Only the adapters (``robostack.vision``, ``robostack.referee``, ``robostack.ssllog``) import this package; the
rest of the stack sees dataclasses in SI units. The schemas are written from the field tables in
shared/reference/ssl_protocols.md (proto2, no package except the 2014 legacy files). Regenerate with
``python -m robostack.proto.regenerate``; a test regenerates into a temporary folder and compares.
"""
