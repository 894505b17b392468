"""The run checked against what its task and robot declared: each limit held or not.

Computed from the log alone (so ``forcectl report RUN_DIR`` gives them too), for
``summary.json``'s ``checks``, the first lines of ``report.md``, the terminal and
``--strict``. Each check gives the declared limit, the worst value over the run, where it
was (phase, t [s], joint) and the margin: how far inside its limit the worst value stayed
(limit − worst for an upper limit, worst − limit for a lower one), negative when broken.
A check passes while ``margin ≥ −tolerance``; one whose limit the task does not declare,
or whose values the log lacks, is ``not applicable`` (never a pass).

Tolerances: ``RELATIVE_TOLERANCE`` of the limit for every limit the solver holds as a
row (the QP's feasibility slack is far below it); for the force, the settling band of the
force metrics (``force_band``), since a force loop (4.14) converges to a bound rather
than holding it to the digit.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.metrics import SETTLING_BAND

PASS, FAIL, NOT_APPLICABLE = "pass", "fail", "not applicable"
RELATIVE_TOLERANCE = 1e-9
"""Floating-point slack of a limit the solver holds as a row, relative to the limit."""
SETTLING_TIME_CONSTANTS = 5.0
"""Force bounds are judged from this many δ1 + δ2 after a phase starts or its contact
begins: (4.14) is δ2 δ1 f̈ + (δ1 + δ2) ḟ + f = f_b, a response whose time constants sum
to δ1 + δ2; after five of them less than 1 % of an initial excursion is left, inside the
2 % band (``force_band``) even from zero force."""
PATH_UNITS = {"segment": "m/s", "circle": "rad/s", "back_and_forth": "m/s"}
"""ṡ's unit per path kind (s in metres along a segment, in radians around a circle)."""


@dataclass(frozen=True)
class Check:
    """One declared limit, judged over the run; values in ``unit``."""

    name: str
    declared: str
    """The rule, as the report states it."""
    unit: str
    status: str
    """``pass``, ``fail`` or ``not applicable``."""
    worst: float | None = None
    limit: float | None = None
    """The limit the worst value is measured against (that joint's, that phase's)."""
    margin: float | None = None
    """Signed distance inside the limit at the worst value; negative: broken."""
    tolerance: float | None = None
    phase: str | None = None
    t: float | None = None
    """[s] of the worst value."""
    joint: str | None = None
    note: str = ""
    """How it was judged (windows, the limit's origin), or why it does not apply."""

    def to_json(self) -> dict[str, Any]:
        """The check as ``summary.json`` holds it, under its name."""
        out = asdict(self)
        del out["name"]
        return out


class Rule(NamedTuple):
    """What a check holds the run to: its name, the rule as the report states it, and
    the unit of its values."""

    name: str
    declared: str
    unit: str


class Where(NamedTuple):
    """Where a worst value was: the phase, the time [s], the joint (what applies)."""

    phase: str | None = None
    t: float | None = None
    joint: str | None = None


def judged(
    rule: Rule,
    worst: float,
    limit: float,
    margin: float,
    tolerance: float,
    where: Where,
    note: str = "",
) -> Check:
    """A check with a value: it passes while ``margin ≥ −tolerance``."""
    status = PASS if margin >= -tolerance else FAIL
    return Check(*rule, status, worst, limit, margin, tolerance, *where, note)


def not_applicable(rule: Rule, why: str) -> Check:
    """A check whose limit the task does not declare or whose values the log lacks."""
    return Check(*rule, NOT_APPLICABLE, note=why)


def force_band(bound: np.ndarray | float) -> np.ndarray:
    """The force checks' tolerance [N]: the settling band of the force metrics, 2 % of the
    bound and at least 0.02 N (``report.metrics.SETTLING_BAND``)."""
    return np.maximum(SETTLING_BAND * np.abs(bound), 0.02)


def smallest(slack: np.ndarray) -> int | None:
    """The flat index of the smallest finite entry (None when there is none)."""
    finite = np.where(np.isfinite(slack), slack, np.inf)
    if not finite.size or not np.isfinite(finite).any():
        return None
    return int(np.argmin(finite))


def checks_json(checks: list[Check]) -> dict[str, dict[str, Any]]:
    """``summary.json``'s ``checks``: each check under its name, in order."""
    return {c.name: c.to_json() for c in checks}


def robot_limits(log: RunLog) -> dict[str, Any]:
    """The robot's limits as the log's metadata records them ({} without)."""
    return dict(json.loads(log.metadata.get("robot", {}).get("limits", "{}") or "{}"))


def stack_items(phase: dict[str, Any], kind: str) -> Iterator[dict[str, Any]]:
    """The items of type ``kind`` in a phase of the resolved task, at any level (a named
    level is ``{name, items}``)."""
    for level in phase.get("stack") or []:
        items = level.get("items", []) if isinstance(level, dict) else level
        yield from (i for i in items if isinstance(i, dict) and i.get("type") == kind)


def failed_checks(summary: dict[str, Any] | None) -> dict[str, dict[str, Any]]:
    """The checks a run's summary says failed, by name (none for a summary without them)."""
    checks = (summary or {}).get("checks") or {}
    return {name: c for name, c in checks.items() if c.get("status") == FAIL}
