"""The quadruped's robot description (URDF + package.xml), installed as data."""
