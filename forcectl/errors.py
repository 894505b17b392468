"""The error hierarchy: one root, user mistakes apart from run-time faults."""


class ForcectlError(Exception):
    """Root of every error forcectl raises on purpose."""


class SpecError(ForcectlError):
    """A task or robot file is wrong: the message names the file, the line and the field.

    ``loc`` (optional) is the field's path in the file, for callers that add file:line.
    """

    def __init__(self, message: str, loc: tuple[str | int, ...] | None = None) -> None:
        super().__init__(message)
        self.loc = loc


class RunFault(ForcectlError):
    """A fault of the run's machine, not of its input (a disk that filled): exit 3, as a
    run that could not go on."""

    exit_code = 3


class SolverUnavailable(ForcectlError):
    """A solver backend was asked for that is unknown or whose package is not installed."""
