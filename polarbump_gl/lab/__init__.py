"""Measurement: the benchmark, the hard cases, the scaling table, timing; called by the commands in cli/."""
