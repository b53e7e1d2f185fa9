"""Scenarios, sweeps, executors, the results store and the report."""
