"""Run metrics computed from the log alone (so ``forcectl report`` can rebuild them)."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.contact_estimate import estimate_metrics
from forcectl.solvers import SolveStatus

TRANSIENT = 1.0
"""Time after a phase starts [s] that counts as its transient (contact peak, settling)."""
SETTLING_BAND = 0.02
"""Force settling band, relative to the reference (2 %), at least 0.02 N."""


def _phase_masks(phases: list[str]) -> dict[str, np.ndarray]:
    arr = np.array(phases)
    return {name: arr == name for name in dict.fromkeys(phases)}


def _finite(x: np.ndarray) -> np.ndarray:
    return x[np.isfinite(x)]


def summary_stats(x: np.ndarray) -> dict[str, float]:
    """Median, 99th percentile and maximum of the finite values (NaN when there are none)."""
    x = _finite(x)
    if not x.size:
        return {"median": float("nan"), "p99": float("nan"), "max": float("nan")}
    return {
        "median": float(np.median(x)),
        "p99": float(np.percentile(x, 99)),
        "max": float(np.max(x)),
    }


def reversals(f: np.ndarray, band: float) -> int:
    """How often the force turns back by more than ``band`` [N] (chatter, an oscillating
    loop): a turn counts once the force has gone ``band`` back from its last extreme
    (hysteresis: a rise that settles counts none, an overshoot one, noise within the band
    none)."""
    if f.size < 2:
        return 0
    start = extreme = float(f[0])
    direction, count = 0, 0  # 0: no way yet, +1 rising, -1 falling
    for value in f[1:].tolist():
        if direction == 0:
            if abs(value - start) > band:
                direction, extreme = (1 if value > start else -1), value
        elif (value - extreme) * direction > 0:
            extreme = value  # further the same way
        elif abs(value - extreme) > band:
            count += 1
            direction, extreme = -direction, value
    return count


def force_metrics(
    t: np.ndarray, f: np.ndarray, ref: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> dict[str, Any]:
    """Metrics of one phase's normal force (time from the phase start)."""
    out: dict[str, Any] = {
        "peak": float(np.max(f)) if f.size else 0.0,
        "mean": float(np.mean(f)) if f.size else 0.0,
    }
    t0 = t[0] if t.size else 0.0
    steady = t - t0 >= TRANSIENT
    out["steady_mean"] = float(np.mean(f[steady])) if np.any(steady) else float("nan")
    if np.all(np.isfinite(ref)) and ref.size:
        e = f - ref
        band = max(SETTLING_BAND * float(np.max(np.abs(ref))), 0.02)
        outside = np.nonzero(np.abs(e) > band)[0]
        settle = (
            0.0
            if not outside.size
            else (float(t[outside[-1] + 1] - t0) if outside[-1] + 1 < t.size else float("nan"))
        )
        if ref[-1] != ref[0]:  # a profile: where it ended too
            out["reference_end"] = float(ref[-1])
        out.update(
            overshoot=max(0.0, float(np.max(e))),
            reversals=reversals(f, band),
        )
        out.update(
            reference=float(ref[0]),
            error_rms=float(np.sqrt(np.mean(e**2))),
            error_max=float(np.max(np.abs(e))),
            settling_time=settle,
            steady_mean_abs_error=float(np.mean(np.abs(e[steady])))
            if np.any(steady)
            else float("nan"),
        )
    if np.all(np.isfinite(lo)) and lo.size:
        inside = (f >= lo - 1e-6) & (f <= hi + 1e-6)
        if lo[-1] != lo[0] or hi[-1] != hi[0]:  # a profile: where the bounds ended too
            out.update(lower_end=float(lo[-1]), upper_end=float(hi[-1]))
        out.update(
            lower=float(lo[0]),
            upper=float(hi[0]),
            steady_within_bounds=float(np.mean(inside[steady])) if np.any(steady) else float("nan"),
            steady_min=float(np.min(f[steady])) if np.any(steady) else float("nan"),
            steady_max=float(np.max(f[steady])) if np.any(steady) else float("nan"),
        )
    return out


def true_force_metrics(
    t: np.ndarray, estimate: np.ndarray, true: np.ndarray, ref: np.ndarray
) -> dict[str, float]:
    """What an estimated force (``sensing: observer``) hides, over one phase: the true
    force's peak and steady mean, its steady error against the reference, and the
    estimate − truth RMS and max [N]."""
    t0 = t[0] if t.size else 0.0
    steady = t - t0 >= TRANSIENT
    gap = estimate - true
    out = {
        "true_peak": float(np.max(true)) if true.size else 0.0,
        "true_steady_mean": float(np.mean(true[steady])) if np.any(steady) else float("nan"),
        "estimate_error_rms": float(np.sqrt(np.mean(gap**2))) if gap.size else float("nan"),
        "estimate_error_max": float(np.max(np.abs(gap))) if gap.size else float("nan"),
    }
    if np.all(np.isfinite(ref)) and ref.size:
        out["true_steady_mean_abs_error"] = (
            float(np.mean(np.abs(true - ref)[steady])) if np.any(steady) else float("nan")
        )
    return out


def status_counts(statuses: list[str]) -> dict[str, int]:
    """How many solves ended in each ``SolveStatus`` (every status named, 0 if none)."""
    counts = {status.value: 0 for status in SolveStatus}
    for status in statuses:
        counts[status] = counts.get(status, 0) + 1
    return counts


def torque_ratios(log: RunLog, robot: dict[str, Any]) -> dict[str, Any]:
    """The largest |τ|/τ_max of the run, overall and per joint (joints with a τ_max), from
    /joint_state's ``torque`` (6.1 with the true contact); {} for logs without it."""
    tau = log.matrix("/joint_state", "torque", full_rows_only=True)
    tau_max = np.asarray(robot.get("torque", []), dtype=float)
    if not tau.size or tau.shape[1] != tau_max.size or np.isnan(tau).all():
        return {}
    known = tau_max > 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.nanmax(np.abs(tau[:, known]), axis=0) / tau_max[known]
    names = [n for n, k in zip(robot["names"], known, strict=True) if k]
    return {
        "torque_max_ratio": float(np.max(ratio)),
        "torque_max_ratio_joint": names[int(np.argmax(ratio))],
        "torque_ratio_by_joint": {n: float(r) for n, r in zip(names, ratio, strict=True)},
    }


def limit_margins(log: RunLog) -> dict[str, Any]:
    robot = json.loads(log.metadata.get("robot", {}).get("limits", "{}"))
    margins = _position_margins(log)
    if margins is None:  # no robot, or a run that ended before its first cycle
        return {}
    qd = log.matrix("/joint_state", "velocity")
    qdd = log.matrix("/joint_state", "acceleration")
    vmax, amax = np.array(robot["velocity"]), np.array(robot["acceleration"])
    out = {
        "position_min_margin": float(np.min(margins[0])),
        "velocity_min_margin": float(np.min(vmax - np.abs(qd))),
        "acceleration_min_margin": float(np.min(amax - np.abs(qdd))),
        "velocity_max_ratio": float(np.max(np.abs(qd) / vmax)),
        "acceleration_max_ratio": float(np.max(np.abs(qdd) / amax)),
    }
    out.update(torque_ratios(log, robot))
    sd = log.column("/path", "sd")
    sd_max = log.column("/path", "sd_max")
    if sd.size:
        out["sd_min"] = float(np.min(sd))
        out["sd_max_excess"] = float(np.max(sd - sd_max))
    return out


def compute_metrics(log: RunLog) -> dict[str, Any]:
    """Compute time per cycle and per part [µs], as every table shows it (the log keeps
    seconds)."""
    return {
        key: {k: 1e6 * v for k, v in summary_stats(log.column("/solver", f"{key}_time")).items()}
        for key in ("cycle", "model", "constraints", "solve")
    }


def _with_empty_phases(log: RunLog, phases: dict[str, Any]) -> dict[str, Any]:
    """Every phase of the task in its order: one that ended before its first cycle (a
    joint move already at its target) is there too, with ``cycles`` 0."""
    names = [p.get("name") for p in log.task.get("phases", []) if isinstance(p, dict)]
    if not names or any(n not in names for n in phases):
        return phases
    started = [e["phase"] for e in log.events if e["kind"] == "phase_start"]
    out = {}
    for name in names:
        if name in phases:
            out[name] = phases[name]
        elif name in started:  # ran, for no cycle
            out[name] = {"duration": 0.0, "cycles": 0}
    return out


def _position_margins(log: RunLog) -> tuple[np.ndarray, list[str]] | None:
    """Per cycle and joint, the distance to the nearer position limit [rad], with the
    joints' names; None without the robot's limits."""
    robot = json.loads(log.metadata.get("robot", {}).get("limits", "{}"))
    q = log.matrix("/joint_state", "position", full_rows_only=True)
    if not robot or not q.size or q.shape[1] != len(robot["lower"]):
        return None
    lower, upper = np.array(robot["lower"]), np.array(robot["upper"])
    return np.minimum(q - lower, upper - q), list(robot["names"])


def _peak(x: np.ndarray) -> float | None:
    """The largest finite value (None when there is none: a robot, an older log)."""
    x = _finite(x)
    return float(np.max(x)) if x.size else None


def normal_yield(log: RunLog) -> np.ndarray:
    """Per cycle, how much deeper the tool truly is than the controller commanded it, in
    contact [m]: the true penetration less the commanded depth along the normal (NaN out
    of contact, or without a truth). A robot that yields under the contact's force (the
    MuJoCo plant's ``computed_torque`` and ``servo`` drives) has it negative; K_amb times
    it is the force that is (5.6), which a force-controlled phase makes up for by pressing
    its reference deeper. The true surface's own height (waviness, 5.25) is not a yield:
    it is taken out. On the kinematic plant it is 0 but for a tilted surface, whose
    normal is not the declared one along which the depth is measured."""
    penetration = log.column("/force", "penetration")
    height = np.nan_to_num(log.column("/force", "surface_height"))  # older: 0
    depth = log.column("/force", "depth")
    return np.where(penetration > 0, penetration - height - depth, np.nan)


def world_truth(log: RunLog) -> dict[str, Any]:
    """The plant's truth over the run: the joints' largest error to the reference they
    were commanded [rad] (``/tracking``; None on a world that follows it exactly, the
    kinematic plant), the tool's deepest penetration of the true surface [m] and its
    largest yield along the normal (``normal_yield``, [m], its size) with the force that
    is at the scene's K_amb [N], and the plant
    (``kind`` and the options the log's ``plant`` record has)."""
    tracking = log.column("/tracking", "peak")
    plant = log.metadata.get("plant", {})
    yielded = _peak(np.abs(normal_yield(log)))
    stiffness = log.task.get("scene", {}).get("surface", {}).get("stiffness")
    return {
        "plant": {
            "kind": plant.get("kind", "kinematic"),
            "config": json.loads(plant.get("config", "null") or "null"),
        },
        "tracking_error_peak": _peak(tracking),
        "penetration_peak": _peak(log.column("/force", "penetration")),
        "normal_yield_peak": yielded,
        "normal_yield_force_peak": (
            float(stiffness) * yielded if yielded is not None and stiffness else None
        ),
    }


def run_metrics(log: RunLog) -> dict[str, Any]:
    """Everything ``summary.json`` holds, per phase and for the whole run."""
    t = log.column("/force", "t")
    f = log.column("/force", "measured")
    f_true = log.column("/force", "true")
    ref = log.column("/force", "reference")
    lo = log.column("/force", "lower")
    hi = log.column("/force", "upper")
    phases = log.strings("/force", "phase")
    tool_t = log.column("/tool", "t")
    path_error = log.column("/tool", "path_error")
    tool_phases = log.strings("/tool", "phase")
    statuses = log.strings("/solver", "status")
    status_phases = log.strings("/solver", "phase")
    observer = log.task.get("sensing", {}).get("mode") == "observer"
    tracking = log.column("/tracking", "peak")
    tracking_masks = _phase_masks(log.strings("/tracking", "phase"))
    margins = _position_margins(log)
    joint_masks = _phase_masks(log.strings("/joint_state", "phase"))
    out_phases: dict[str, Any] = {}
    estimates = estimate_metrics(log)
    tool_masks = _phase_masks(tool_phases)
    for name, m in _phase_masks(phases).items():
        entry: dict[str, Any] = {
            "start": float(t[m][0]),
            "duration": float(t[m][-1] - t[m][0]),
            "cycles": int(np.count_nonzero(m)),
            "force_end": float(f_true[m][-1]),
        }
        if name in estimates:
            entry["stiffness_estimate"] = estimates[name]
        if np.any(np.isfinite(ref[m])) or np.any(np.isfinite(lo[m])):
            entry["force"] = force_metrics(t[m], f[m], ref[m], lo[m], hi[m])
            if observer:
                entry["force"].update(true_force_metrics(t[m], f[m], f_true[m], ref[m]))
        else:  # the contact, not an observer's estimate no row uses (the truth if known)
            seen = f_true[m] if np.all(np.isfinite(f_true[m])) else f[m]
            entry["force_peak"] = float(np.max(seen))
        pe = path_error[tool_masks.get(name, np.zeros_like(tool_t, dtype=bool))]
        if _finite(pe).size:
            # [mm], as the tables show it (the log keeps metres, like every position)
            entry["path_error_max_mm"] = 1000 * float(np.max(_finite(pe)))
            entry["path_error_rms_mm"] = 1000 * float(np.sqrt(np.mean(_finite(pe) ** 2)))
        if margins is not None and name in joint_masks and joint_masks[name].any():
            margin, names = margins
            in_phase = margin[joint_masks[name]].min(axis=0)
            entry["position_min_margin"] = float(in_phase.min())
            entry["position_min_margin_joint"] = names[int(np.argmin(in_phase))]
        if name in tracking_masks:
            entry["tracking_error_peak"] = float(np.max(tracking[tracking_masks[name]]))
        entry["solver_status"] = status_counts(
            [s for s, p in zip(statuses, status_phases, strict=True) if p == name]
        )
        out_phases[name] = entry
    # every phase's: a contact outside the force phases (an approach, a retract) counts
    contact_peak = max(
        (p["force"]["peak"] if "force" in p else p["force_peak"] for p in out_phases.values()),
        default=0.0,
    )
    outcome = log.metadata.get("outcome", {})
    code = str(outcome.get("exit_code", ""))
    return {
        "outcome": {
            "status": outcome.get("status", ""),
            "exit_code": int(code) if code.lstrip("-").isdigit() else None,
            "message": outcome.get("message", ""),
        },
        "phases": _with_empty_phases(log, out_phases),
        "contact_peak": contact_peak,
        **world_truth(log),
        "sensing": "observer" if observer else "ideal",
        "limits": limit_margins(log),
        "solver_status": status_counts(statuses),
        "compute_time_us": compute_metrics(log),
        "warnings": [e["message"] for e in log.events if e["kind"] == "warning"],
        "events": [
            {"t": e["t"], "phase": e["phase"], "kind": e["kind"], "message": e["message"]}
            for e in log.events
        ],
        "transient": TRANSIENT,
    }
