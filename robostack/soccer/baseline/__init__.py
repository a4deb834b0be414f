"""The baseline team of issue 9: a conventional STP team (skills, tactics, plays) to measure the order-based
team against. :class:`BaselineTeam` is what the pipeline takes; the modules below are its layers.

- :mod:`~robostack.soccer.baseline.situation`: the configuration and one tick's inputs and limits;
- :mod:`~robostack.soccer.baseline.geometry`: open goal, clear lanes, ball prediction, interception;
- :mod:`~robostack.soccer.baseline.skills`: one robot's actions, all through one motion call;
- :mod:`~robostack.soccer.baseline.tactics`: the ball handler's shoot/pass choice, receivers, markers, keeper;
- :mod:`~robostack.soccer.baseline.roles`: roles and their optimal assignment (scipy);
- :mod:`~robostack.soccer.baseline.plays`: the play for the game state and its roles;
- :mod:`~robostack.soccer.baseline.team`: the team.
"""

from robostack.soccer.baseline.plays import Play
from robostack.soccer.baseline.situation import BaselineConfig
from robostack.soccer.baseline.team import BaselineTeam

__all__ = ["BaselineConfig", "BaselineTeam", "Play"]
