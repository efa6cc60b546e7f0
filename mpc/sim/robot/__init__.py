"""Simulation stage, robot model: the arm (robot), its kinematics, sensors and hands."""
