"""robostack: RoboCup Small Size League soccer on order-based control (Li & D'Andrea).

The layers show in the folders (shared/DESIGN.md §3): ``robostack.core`` is the paper and imports nothing else
of the project; adapters (``vision``, ``referee``, ``radio``, ``recording``) know wire formats, not policies.
"""

__version__ = "0.1.0"
