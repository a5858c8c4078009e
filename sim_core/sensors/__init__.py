"""Sensors: attitude measurement noise and rate gyros, with per-member reproducible draws."""
