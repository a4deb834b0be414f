"""F180 soccer on top of the core: control laws, teams, and (later) the paper's nine EAs and ordering."""
