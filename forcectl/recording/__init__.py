"""MCAP recording of runs and reading them back."""
