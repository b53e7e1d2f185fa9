"""Estimation, feedback control (stabilizer), inverse kinematics and the controller."""
