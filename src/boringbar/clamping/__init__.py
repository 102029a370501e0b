"""Clamp screws: ISO thread data, spring stiffness, torque to preload, house layouts."""
