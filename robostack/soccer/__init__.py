"""F180 soccer on top of the model: control laws, the ``Team`` protocol the pipeline calls, the baseline STP team
(:mod:`robostack.soccer.baseline`) and the idle and random reference teams (:mod:`robostack.soccer.simple_teams`)."""
