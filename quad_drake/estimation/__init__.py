"""The belief's estimators: what the robot's computer makes of its sensors."""
