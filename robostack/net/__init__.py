"""UDP input shared by the vision and referee adapters: one receiver, one decoding wrapper, one counter."""
