"""Foot-force distribution (paper Sec. III): the QP, its neural network, and
the wrench the feet must supply."""
