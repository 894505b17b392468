"""The force the controller sees: ideal or sensorless sensing, the momentum observer,
friction model and identification, conditioning of the estimate (ch. 6)."""
