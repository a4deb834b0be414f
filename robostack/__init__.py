"""robostack: RoboCup Small Size League soccer on order-based control (Li & D'Andrea).

The layers show in the folders (shared/DESIGN.md §3): ``robostack.core`` is the paper and imports nothing else
of the project; ``robostack.model`` holds the stack's own terms (world, game, command); the adapters
(``vision``, ``referee``, ``radio``, and ``net``, ``proto``, ``ssllog`` beneath them) know wire formats and the
model, never policies; ``soccer`` and ``safety`` see only the core and the model; ``pipeline`` composes them.
Beneath them all, beside the error root, ``robostack.config`` is how every layer declares its configuration;
``team_config`` gathers one team's.
"""

__version__ = "0.1.0"
