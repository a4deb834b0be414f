"""Command-line groups of ``robostack``; one module a group, imported lazily by ``robostack.cli``."""
