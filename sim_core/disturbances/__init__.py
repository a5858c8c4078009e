"""Disturbances: structured time functions declared in scenario files (no eval)."""
