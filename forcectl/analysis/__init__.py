"""Analyses of the method: force-loop stability."""
