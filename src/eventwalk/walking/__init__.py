"""The orchestrator: the walking controller\x27s cycle as a list of stage calls."""
