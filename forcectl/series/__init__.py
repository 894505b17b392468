"""Experiment series: sweeps over task parameters, run by local processes or Ray, and
the regression check against baselines built on them."""
