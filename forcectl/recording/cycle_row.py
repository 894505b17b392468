"""A control cycle's logged values as one row of doubles, and the messages made from it.

The run fills the row (its views take the kernels' output directly) and hands it to its
log whole: ``LogWriter`` makes the cycle's messages at once, a log process
(``forcectl.recording.process``) gets the row's bytes (about a third of the size of the
JSON messages) and makes the same messages on its own core. Either way the messages are
made here, by one function, so the log is the same record for record.

A row has its scalars first, then its vectors; what a cycle does not have (no path, no
force reference, no measured torques) is a flag bit. The phase's name, the stack's level
names and the joint names, which change only with the phase, are the row's ``RowLayout``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from forcectl.recording.sink import MessageSink, write_joint_state
from forcectl.solvers import SolveStatus

STATUSES: tuple[str, ...] = tuple(status.value for status in SolveStatus)
"""A solve's status in the row: its index here."""

SCALARS = (
    "t", "flags", "status",
    "s", "sd", "sdd", "s_ref", "sd_ref", "sd_max", "s_end",
    "path_error",
    "measured", "true", "reference", "lower", "upper", "depth", "penetration", "height",
    "stiffness", "stiffness_low", "stiffness_high", "delta1", "pole_radius", "sample",
    "model_time", "constraints_time", "solve_time", "cycle_time", "qp_solves",
)  # fmt: skip
"""The row's first doubles, in this order; the spans below are where the run writes them."""


def _span(first: str, last: str) -> slice:
    return slice(SCALARS.index(first), SCALARS.index(last) + 1)


HEAD = _span("t", "status")
PATH_VALUES = _span("s", "s_end")
AT_PATH_ERROR = SCALARS.index("path_error")
FORCE_VALUES = _span("measured", "depth")
AT_TRUTH = _span("penetration", "height")
ESTIMATE_VALUES = _span("stiffness", "sample")
SOLVER_VALUES = _span("model_time", "qp_solves")
STATUS_INDEX = {status: k for k, status in enumerate(SolveStatus)}

# flag bits: the parts of a cycle's messages that are there
(
    PATH, EFFORT, TANGENTIAL, POSITION_REF, PATH_ERROR, REFERENCE, LOWER, UPPER, TRUTH, TRACKING,
    ESTIMATE,
) = (1 << k for k in range(11))  # fmt: skip
SAMPLES = ("learnt", "no_contact", "no_motion", "inconsistent")
"""What a cycle's sample did to the stiffness estimate (``constraints.stiffness.Sample``)."""


@dataclass(frozen=True)
class RowLayout:
    """What the rows of one phase's cycles share; ``key``: its number in the log."""

    key: int
    phase: str
    joints: tuple[str, ...]
    levels: tuple[str, ...]

    def encode(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def decode(cls, fields: dict[str, Any]) -> RowLayout:
        return cls(
            int(fields["key"]),
            str(fields["phase"]),
            tuple(fields["joints"]),
            tuple(fields["levels"]),
        )


class CycleRow:
    """One cycle's row: ``data`` (float64), with a view per vector field."""

    def __init__(self, layout: RowLayout, data: np.ndarray | None = None) -> None:
        n, levels = len(layout.joints), len(layout.levels)
        sizes = {
            "position": n, "velocity": n, "acceleration": n, "effort": n, "torque": n,
            "tool_position": 3, "orientation_xzx": 3, "position_ref": 3,
            "tangential": 2, "residuals": levels, "contact_force": 3, "tracking_error": n,
        }  # fmt: skip
        size = len(SCALARS) + sum(sizes.values())
        if data is None:
            data = np.zeros(size)
        elif data.shape != (size,):
            raise ValueError(f"a row of phase '{layout.phase}' has {size} doubles, not {data.size}")
        self.layout, self.data = layout, data
        start = len(SCALARS)
        views: dict[str, np.ndarray] = {}
        for name, k in sizes.items():
            views[name] = data[start : start + k]
            start += k
        self.position, self.velocity, self.acceleration = (
            views["position"], views["velocity"], views["acceleration"],
        )  # fmt: skip
        self.effort, self.torque = views["effort"], views["torque"]
        self.tool_position, self.orientation_xzx = views["tool_position"], views["orientation_xzx"]
        self.position_ref, self.tangential = views["position_ref"], views["tangential"]
        self.residuals = views["residuals"]
        self.tracking_error = views["tracking_error"]
        """q − q_ref [rad], the world's truth (``TRACKING``)."""
        self.contact_force = views["contact_force"]
        """The surface's force on the tool [N, world frame], whence the log's τ (6.1): in
        no message of its own."""

    def copy(self) -> CycleRow:
        return CycleRow(self.layout, self.data.copy())

    def write_messages(self, log: MessageSink) -> None:
        """The cycle's messages into ``log``, in the order of the channels' schemas:
        ``/joint_state`` and ``/joint_states``, ``/path`` (path phases only), ``/tool``,
        ``/force``, ``/tracking`` (worlds that track a reference), ``/contact_estimate``
        (phases whose force rows estimate the stiffness), ``/solver``; every one carries
        ``t`` and the phase."""
        (
            t, flags_f, status, s, sd, sdd, s_ref, sd_ref, sd_max, s_end, error,
            measured, true, reference, lower, upper, depth, penetration, height,
            stiffness, stiffness_low, stiffness_high, delta1, pole_radius, sample,
            t_model, t_constraints, t_solve, t_total, qp_solves,
        ) = self.data[: len(SCALARS)].tolist()  # fmt: skip
        flags, phase = int(flags_f), self.layout.phase
        names = list(self.layout.joints)
        write_joint_state(
            log, t, phase, names, self.position, self.velocity, self.acceleration,
            self.effort if flags & EFFORT else None, self.torque,
        )  # fmt: skip
        if flags & PATH:
            log.write(
                "/path",
                t,
                {
                    "t": t, "phase": phase, "s": s, "sd": sd, "sdd": sdd, "s_ref": s_ref,
                    "sd_ref": sd_ref, "sd_max": sd_max, "s_end": s_end,
                },
            )  # fmt: skip
        log.write(
            "/tool",
            t,
            {
                "t": t,
                "phase": phase,
                "position": self.tool_position,
                "orientation_xzx": self.orientation_xzx,
                "position_ref": self.position_ref if flags & POSITION_REF else None,
                "path_error": error if flags & PATH_ERROR else None,
            },
        )
        log.write(
            "/force",
            t,
            {
                "t": t,
                "phase": phase,
                "measured": measured,
                "true": true,
                "reference": reference if flags & REFERENCE else None,
                "lower": lower if flags & LOWER else None,
                "upper": upper if flags & UPPER else None,
                "depth": depth,
                "penetration": penetration if flags & TRUTH else None,
                "surface_height": height if flags & TRUTH else None,
                "tangential": self.tangential if flags & TANGENTIAL else None,
            },
        )
        if flags & TRACKING:
            tracking = self.tracking_error
            log.write(
                "/tracking",
                t,
                {
                    "t": t,
                    "phase": phase,
                    "error": tracking,
                    "peak": float(np.max(np.abs(tracking))) if tracking.size else 0.0,
                },
            )
        if flags & ESTIMATE:
            log.write(
                "/contact_estimate",
                t,
                {
                    "t": t, "phase": phase, "stiffness": stiffness, "low": stiffness_low,
                    "high": stiffness_high, "delta1": delta1, "pole_radius": pole_radius,
                    "sample": SAMPLES[int(sample)],
                },
            )  # fmt: skip
        residuals = self.residuals
        log.write(
            "/solver",
            t,
            {
                "t": t,
                "phase": phase,
                "status": STATUSES[int(status)],
                "levels": list(self.layout.levels),
                "residuals": residuals
                if np.isfinite(residuals).all()
                else np.where(np.isfinite(residuals), residuals, -1.0),
                "model_time": t_model,
                "constraints_time": t_constraints,
                "solve_time": t_solve,
                "cycle_time": t_total,
                "qp_solves": qp_solves,
            },
        )
