"""The truth: the quadruped plant, its sensors and the push on it."""
