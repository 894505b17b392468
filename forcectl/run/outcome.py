"""What a run ends with and reports while it goes: its outcome, the exit codes of the
commands that run it, and the progress it gives a display."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from forcectl.report.checks import failed_checks

EXIT_OK = 0
EXIT_CRASH = 1
EXIT_FAULT = 3
EXIT_LIMIT_NOT_HELD = 4
"""``--strict`` (run, check, sweep): a run ended well but broke a declared limit
(``report.checks``)."""
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143
"""128 + SIGTERM, the shell's convention."""


def strict_exit_code(code: int, summaries: Iterable[dict[str, Any] | None], strict: bool) -> int:
    """A command's exit code from its own (``code``) and its runs' summaries: with
    ``strict``, a command that would exit 0 exits ``EXIT_LIMIT_NOT_HELD`` when a run
    broke a declared limit; any other code (a fault, a regression, a stop) comes first."""
    if strict and code == EXIT_OK and any(failed_checks(s) for s in summaries):
        return EXIT_LIMIT_NOT_HELD
    return code


@dataclass(frozen=True)
class RunProgress:
    """Where a run is, for a progress display."""

    t: float
    """Simulated time [s]."""
    phase_index: int
    phase: str
    fraction: float | None
    """How far the phase is, 0..1: s over the path's end, the elapsed share of a timed
    phase or of the joint move's planned duration (None: not known)."""
    stage: str = "simulating"
    """``simulating``, then ``writing the report`` after the loop."""


Progress = Callable[[RunProgress], None]
"""Called now and then (every 50 cycles, and once after the loop)."""


@dataclass
class Outcome:
    status: str
    """``completed``; ``failed`` (solver failure, non-finite solution, timeout);
    ``interrupted`` (Ctrl-C); ``terminated`` (SIGTERM); ``crashed``."""
    exit_code: int
    message: str = ""
    warnings: list[str] = field(default_factory=list)
    detail: str = ""
    """Traceback of a crash, for error.txt."""
