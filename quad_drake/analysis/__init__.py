"""What a run's log says: metrics and figures."""
