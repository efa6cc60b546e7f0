"""Simulation stage, world: the physics client (world), scenes and recording."""
