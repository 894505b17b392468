"""Experiment series: sweeps over task parameters, run by local processes or Ray."""
