"""Sensorless force: friction model, momentum observer, conditioning of the estimate (ch. 6)."""
