"""Simulation: the tick clock, the plant simulator and the offline closed loop."""
