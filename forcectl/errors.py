"""The error hierarchy: one root, user mistakes apart from run-time faults."""


class ForcectlError(Exception):
    """Root of every error forcectl raises on purpose."""


class SpecError(ForcectlError):
    """A task or robot file is wrong: the message names the file, the line and the field."""


class SolverUnavailable(ForcectlError):
    """A solver backend was asked for that is unknown or whose package is not installed."""
