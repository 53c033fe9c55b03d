"""Runnable diagram scripts and the named scenarios (scenarios.yaml)."""
