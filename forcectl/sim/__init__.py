"""Simulated plant and contact."""
