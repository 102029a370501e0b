"""File formats: UFF datasets 58 / 58b, atomic writes."""
