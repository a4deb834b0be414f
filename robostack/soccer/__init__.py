"""F180 soccer on top of the model: control laws, the ``Team`` protocol the pipeline calls, and a scripted
role-assignment team. The paper's nine EAs and their ordering are not here yet (issue 9)."""
