"""Benchmarks (``quad-drake bench``, ``make bench``): ratios measured in one run.

The machine is noisy, so every comparison is a ratio of timings taken in the
same run, each the median of several repeats. ``speed``: real-time factors
and the per-callback cost of a plant step; ``force``: the force network
against the reference QP, and the integrators of the closed loop.
"""
