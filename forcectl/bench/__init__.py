"""Benchmarks that print figures: backends on recorded and on generated stacks."""
