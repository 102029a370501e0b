"""Experiment matrices run on the twin or on measured files, and their results."""
