"""The plant: aircraft parameters, the dynamics (II.1)-(II.2) and its input models."""
