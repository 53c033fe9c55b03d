"""Robots as data: the scenario field `robot` and the description read from its model."""
