"""F180 soccer on top of the model: control laws, the ``Team`` protocol the pipeline calls, a scripted
role-assignment team (``scripted``) and the order-based team (``ordered``: the paper's nine EAs and the set-piece
EAs, picked by Algorithm 1 from the orderings in ``orderings/paper.toml``)."""
