"""Game-controller input: the Referee wire format and the GameState machine."""
