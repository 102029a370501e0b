"""Nonlinear clamp simulation: filter method and ODE method (report sections 2.4, 3.3)."""
