"""F180 soccer on top of the model: control laws, the ``Team`` protocol the pipeline calls, the order-based team
(:mod:`robostack.soccer.ordered`: the paper's nine EAs and the set-piece EAs, picked by Algorithm 1 from the
orderings in ``orderings/paper.toml``), the baseline STP team (:mod:`robostack.soccer.baseline`) and the idle and
random reference teams (:mod:`robostack.soccer.simple_teams`)."""
