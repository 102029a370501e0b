"""The digital twin of the report's test rig (building blocks; the campaign comes later)."""
