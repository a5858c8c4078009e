"""Actuators: the chain from a controller's command to what the plant receives
(allocation, saturation, first-order lag, faults, distribution) and wheel friction."""
