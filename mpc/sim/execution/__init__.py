"""Simulation stage, execution: the runner, event detectors, traces and controllers."""
