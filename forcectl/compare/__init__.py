"""Solver comparison: open-loop replay of recorded problems, closed-loop runs per backend."""
