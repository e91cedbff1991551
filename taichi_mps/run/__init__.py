"""The run: the Simulation loop, its schedule, probes and recorders, checkpoints and the summary."""
