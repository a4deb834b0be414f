"""Log replay: a recorded team re-run on its recorded inputs and clock, its radio frames compared byte for byte.

:func:`read_log` reads a recording (``robostack sim --record``, later the field daemon's), :func:`replay_log`
replays each of its teams (``robostack replay FILE.mcap --check``). docs/decisions.md, "Replay (issue 11)".
"""

from robostack.replay.log import RecordingLog, TeamLog, read_log
from robostack.replay.replayer import Difference, TeamReplay, replay_log, replay_team

__all__ = ["Difference", "RecordingLog", "TeamLog", "TeamReplay", "read_log", "replay_log", "replay_team"]
