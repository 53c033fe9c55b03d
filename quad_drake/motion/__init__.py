"""Desired foot motions in the hip frames."""
