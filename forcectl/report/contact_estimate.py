"""What an online stiffness estimate did in a run (``/contact_estimate``): its metrics per
phase, the report's line, and its figure — K̂ with its interval against the true
stiffness, δ1 and the worst pole radius of the force loop (4.27) the interval allowed.

The true stiffness is the simulator's: the true force over the true penetration, in
contact (5.6); a log from a robot has neither, and the figure shows the estimate alone.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.document import fmt
from forcectl.report.plotting import pyplot, save_with_margins
from forcectl.report.time_axes import Series, time_axes

TOPIC = "/contact_estimate"
MIN_PENETRATION = 1e-5
"""The true stiffness is read where the tool is this deep in the true surface [m]."""
WITHIN = 0.05
"""K̂ has caught up with the true stiffness once within this fraction of it."""


def true_stiffness(log: RunLog) -> np.ndarray:
    """Per ``/force`` message: the true force over the true penetration [N/m] (5.6), NaN
    out of contact or without a truth."""
    f = log.column("/force", "true")
    p = log.column("/force", "penetration")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(p > MIN_PENETRATION, f / p, np.nan)


def estimate_metrics(log: RunLog) -> dict[str, dict[str, Any]]:
    """Per phase that estimated: K̂ at its end and its interval, the samples learnt, the δ1
    range, the worst pole radius, and the true stiffness at the end (when known) with
    K̂'s relative error to it."""
    t = log.column(TOPIC, "t")
    if not t.size:
        return {}
    phases = np.array(log.strings(TOPIC, "phase"))
    K, low, high = (log.column(TOPIC, k) for k in ("stiffness", "low", "high"))
    delta1, radius = log.column(TOPIC, "delta1"), log.column(TOPIC, "pole_radius")
    learnt = np.array(log.strings(TOPIC, "sample")) == "learnt"
    truth = true_stiffness(log)
    force_phases = np.array(log.strings("/force", "phase"))
    out: dict[str, dict[str, Any]] = {}
    for name in dict.fromkeys(phases.tolist()):
        m = phases == name
        entry: dict[str, Any] = {
            "final": float(K[m][-1]),
            "final_low": float(low[m][-1]),
            "final_high": float(high[m][-1]),
            "samples": int(np.count_nonzero(learnt[m])),
            "delta1_min": float(np.min(delta1[m])),
            "delta1_max": float(np.max(delta1[m])),
            "pole_radius_max": _max(radius[m]),
        }
        in_phase = force_phases == name
        known = truth[in_phase]
        finite = np.isfinite(known)
        if finite.any():
            entry["true_final"] = float(known[finite][-1])
            entry["final_error"] = float(K[m][-1] / known[finite][-1] - 1.0)
            if known.size == np.count_nonzero(m):  # one estimate a cycle, as /force
                entry["catch_up_max"] = catch_up(t[m], K[m], known)
        out[name] = entry
    return out


def catch_up(t: np.ndarray, K: np.ndarray, truth: np.ndarray) -> float | None:
    """The longest time [s] K̂ stayed more than ``WITHIN`` off the true stiffness while in
    contact (after the first contact, or a change along the path: a soft patch, its rim);
    None without a contact, NaN if K̂ was still off when the phase ended."""
    longest: float | None = None
    since: float | None = None  # when K̂ last went off
    for k in range(t.size):
        if not np.isfinite(truth[k]):
            continue
        off = abs(K[k] / truth[k] - 1.0) > WITHIN
        if off and since is None:
            since = float(t[k])
        elif not off:
            longest = max(longest or 0.0, float(t[k]) - since if since is not None else 0.0)
            since = None
    return float("nan") if since is not None else longest


def _max(x: np.ndarray) -> float | None:
    x = x[np.isfinite(x)]
    return float(np.max(x)) if x.size else None


def estimate_lines(phases: dict[str, Any]) -> list[str]:
    """One line per phase that estimated the stiffness (the report, the terminal)."""
    lines = []
    for name, entry in phases.items():
        e = entry.get("stiffness_estimate")
        if e is None:
            continue
        line = (
            f"stiffness estimate ({name}): K̂ {e['final']:.0f} N/m "
            f"({e['final_low']:.0f}–{e['final_high']:.0f}, {e['samples']} samples learnt)"
        )
        if "true_final" in e:
            line += f", true {e['true_final']:.0f} N/m ({100 * e['final_error']:+.1f} %)"
        lag = e.get("catch_up_max")
        if lag is not None and math.isfinite(lag):
            line += f", never more than {fmt(lag)} s off it by > {100 * WITHIN:g} %"
        elif "true_final" in e and lag is not None:
            line += f", more than {100 * WITHIN:g} % off it at the end"
        d1 = (
            f"{fmt(e['delta1_min'])} s"
            if e["delta1_min"] == e["delta1_max"]
            else f"{fmt(e['delta1_min'])}–{fmt(e['delta1_max'])} s"
        )
        line += f"; δ1 {d1}"
        if e["pole_radius_max"] is not None:
            line += f"; worst pole radius over the interval {e['pole_radius_max']:.4f} (4.27)"
        lines.append(line)
    return lines


def estimate_figure(log: RunLog, path: Path) -> bool:
    """K̂ with its interval and the true stiffness (top), δ1 and the worst pole radius
    (bottom); False when no phase estimated."""
    t = log.column(TOPIC, "t")
    if not t.size:
        return False
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5.4), sharex=True)
    K, low, high = (log.column(TOPIC, k) for k in ("stiffness", "low", "high"))
    top.fill_between(t, low, high, color="tab:blue", alpha=0.2, lw=0, label="interval (±3σ)")
    series: list[Series] = [(K, {"color": "tab:blue", "lw": 1.2, "label": "K̂"})]
    time_axes(top, log, TOPIC, series, "stiffness [N/m]")
    truth, t_force = true_stiffness(log), log.column("/force", "t")
    span = (t_force >= t[0]) & (t_force <= t[-1])  # the phases that estimated
    if np.isfinite(truth[span]).any():
        top.plot(
            t_force[span], truth[span], color="tab:green", lw=0.9, ls="--",
            label="true (f / penetration)",
        )  # fmt: skip
    top.set_yscale("log")
    top.legend(loc="best", fontsize=8)
    top.set_xlabel("")
    delta1 = [(1000 * log.column(TOPIC, "delta1"), {"color": "tab:orange", "lw": 1.2})]
    time_axes(bottom, log, TOPIC, delta1, "δ1 [ms]")
    radius = bottom.twinx()
    radius.plot(t, log.column(TOPIC, "pole_radius"), color="tab:purple", lw=0.9)
    radius.set_ylabel("worst pole radius (4.27)", color="tab:purple")
    save_with_margins(fig, path, right=0.88)
    return True
