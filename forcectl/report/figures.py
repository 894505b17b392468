"""Figures in the style of the thesis (Fig. 5.3/5.4, 5.7/5.8), from the log alone."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.contact_estimate import estimate_figure
from forcectl.report.metrics import normal_yield
from forcectl.report.parallel import Draw, draw_all
from forcectl.report.plotting import envelope, pyplot, quiet_place, save_with_margins
from forcectl.report.time_axes import Series, time_axes

DISTURBED = ("waviness", "orientation_error")
"""Scene keys that put the true surface off the declared plane: the penetration from the
declared plane is then not the force over K_amb."""


def _force_series(log: RunLog) -> list[Series]:
    measured = log.column("/force", "measured")
    true = log.column("/force", "true")
    series: list[Series] = [(measured, {"color": "tab:blue", "lw": 1.2, "label": "measured f"})]
    if not np.allclose(true, measured, equal_nan=True):
        series.append((true, {"color": "tab:green", "lw": 0.8, "label": "true f"}))
    series += [
        (log.column("/force", "reference"), {"color": "tab:red", "lw": 1.0, "label": "reference"}),
        (
            log.column("/force", "lower"),
            {"color": "tab:red", "lw": 0.8, "ls": "--", "label": "bounds"},
        ),
        (log.column("/force", "upper"), {"color": "tab:red", "lw": 0.8, "ls": "--"}),
    ]
    return series


def _contact_window(log: RunLog) -> tuple[float, float] | None:
    """From just before the first contact to 1.5 s after it."""
    t = log.column("/force", "t")
    hit = np.nonzero(log.column("/force", "true") > 0.0)[0]
    if not hit.size:
        return None
    t0 = float(t[hit[0]])
    return t0 - 0.2, t0 + 1.5


def force_figure(log: RunLog, path: Path) -> None:
    """Normal force with reference and bounds (Fig. 5.4, 5.8), and a zoom on the contact."""
    plt = pyplot()
    window = _contact_window(log)
    if window is None:
        fig, ax = plt.subplots(figsize=(8, 3.6))
        time_axes(ax, log, "/force", _force_series(log), "normal force [N]")
    else:
        fig, (ax, zoom) = plt.subplots(
            1, 2, figsize=(11, 3.6), gridspec_kw={"width_ratios": [2, 1]}
        )
        time_axes(ax, log, "/force", _force_series(log), "normal force [N]")
        time_axes(zoom, log, "/force", _force_series(log), "normal force [N]", window)
        zoom.set_title("contact transient", fontsize=9)
    save_with_margins(fig, path)


def _force_controlled(log: RunLog) -> np.ndarray:
    """Per /tool message: whether its phase has a force reference or bounds (from /force)."""
    phases = log.strings("/force", "phase")
    target = np.isfinite(log.column("/force", "reference")) | np.isfinite(
        log.column("/force", "lower")
    )
    controlled = {p for p, flag in zip(phases, target, strict=True) if flag}
    return np.array([p in controlled for p in log.strings("/tool", "phase")], dtype=bool)


def normal_position_figure(log: RunLog, path: Path) -> None:
    """Tool position along the surface normal (Fig. 5.3, 5.7): its reference where a phase
    controls the position; in force-controlled phases, where nothing tracks x, the
    penetration with the force it means at the scene's K_amb (5.6), zoomed."""
    plt = pyplot()
    pos = log.matrix("/tool", "position")
    ref = log.matrix("/tool", "position_ref")
    forced = _force_controlled(log) if pos.size else np.zeros(0, dtype=bool)
    on_path = np.isfinite(ref[:, 0]) if ref.size else np.zeros(0, dtype=bool)
    series: list[Series] = []
    if pos.size and ref.size:
        # path phases only: in joint moves the surface frame is still being placed
        x = np.where(on_path, pos[:, 0], np.nan) * 1000
        x_ref = np.where(on_path & ~forced, ref[:, 0], np.nan) * 1000
        series.append((x, {"color": "tab:blue", "lw": 1.2, "label": "tool x (normal)"}))
        series.append((x_ref, {"color": "tab:red", "lw": 1.0, "label": "position reference"}))
    if not forced.any():
        fig, ax = plt.subplots(figsize=(8, 3.6))
        time_axes(ax, log, "/tool", series, "position along the normal [mm]\n(> 0: inside)")
        save_with_margins(fig, path)
        return
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11, 3.6), gridspec_kw={"width_ratios": [2, 1]})
    time_axes(ax, log, "/tool", series, "position along the normal [mm]\n(> 0: inside)")
    t = log.column("/tool", "t")
    depth = np.where(forced, pos[:, 0], np.nan) * 1000
    keep = envelope(t.size, depth)
    zoom.plot(t[keep], depth[keep], color="tab:blue", lw=1.2)
    zoom.axhline(0.0, color="0.5", lw=0.8, ls=":")
    zoom.set_xlim(float(np.min(t[forced])), float(np.max(t[forced])))
    zoom.set_xlabel("t [s]")
    zoom.set_ylabel("penetration [mm]")
    zoom.set_title("force-controlled phases: no position reference", fontsize=9)
    zoom.grid(alpha=0.3)
    scene = log.task.get("scene", {})
    stiffness = scene.get("surface", {}).get("stiffness")
    flat = not any(scene.get(key) for key in DISTURBED)
    if stiffness and flat:  # the right axis reads the same curve as K_amb · x (5.6)
        k = float(stiffness) / 1000.0  # N per mm
        right = zoom.secondary_yaxis("right", functions=(lambda x: k * x, lambda f: f / k))
        right.set_ylabel(f"K_amb · x [N] (K_amb = {float(stiffness):g} N/m)")
    elif stiffness:  # x is from the declared plane; the true surface is elsewhere
        true = np.interp(t, log.column("/force", "t"), log.column("/force", "true"))
        depth = np.where(forced, true / float(stiffness), np.nan) * 1000
        zoom.plot(t[keep], depth[keep], color="tab:green", lw=1.0, label="f_true / K_amb")
        zoom.plot([], [], color="tab:blue", lw=1.2, label="x (declared plane)")
        zoom.legend(fontsize=8, loc=quiet_place(zoom, 2))
    save_with_margins(fig, path, right=0.95 if stiffness and flat else 0.2)


def path_gain(log: RunLog) -> np.ndarray:
    """|G| = |∂g/∂s| at every /path sample: 1 on segments (s in metres), r·k on circles
    (s an angle over k, 5.16–5.17), so |G| ṡ is the speed along the path [m/s]."""
    gains = {}
    for phase in log.task.get("phases", []):
        circle = (phase.get("path") or {}).get("circle")
        gains[phase.get("name")] = float(circle["radius"]) * float(circle["k"]) if circle else 1.0
    return np.array([gains.get(p, 1.0) for p in log.strings("/path", "phase")])


def path_speed_figure(log: RunLog, path: Path) -> None:
    """The speed along the path |G| ṡ against the planner's and its limit, per path phase,
    in mm/s whatever the path (ṡ itself is m/s on a segment, rad/s on a circle), and its
    gap to the plan below (the curves lie on top of each other at full speed)."""
    plt = pyplot()
    gain = path_gain(log) * 1000  # mm per unit of s
    sd, sd_ref = log.column("/path", "sd") * gain, log.column("/path", "sd_ref") * gain
    series: list[Series] = [
        (
            log.column("/path", "sd_max") * gain,
            {"color": "tab:red", "lw": 1.0, "ls": "--", "label": "limit |G| ṡ_max"},
        ),
        (sd_ref, {"color": "tab:orange", "lw": 2.5, "alpha": 0.6, "label": "planned |G| ṡ_ref"}),
        (sd, {"color": "tab:blue", "lw": 1.0, "label": "|G| ṡ"}),
    ]
    fig, (ax, err) = plt.subplots(
        2, 1, figsize=(8, 4.4), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    time_axes(ax, log, "/path", series, "speed along the path [mm/s]")
    ax.set_xlabel("")
    gap = [(sd - sd_ref, {"color": "tab:blue", "lw": 1.0})]
    time_axes(err, log, "/path", gap, "gap to plan\n[mm/s]")
    save_with_margins(fig, path, left=1.0)


def path_plane_figure(log: RunLog, path: Path) -> None:
    """The tool's path in the surface plane (y, z of the surface frame) against the
    reference g(s) of each path phase, and the path error against time (log scale)."""
    plt = pyplot()
    pos, ref = log.matrix("/tool", "position"), log.matrix("/tool", "position_ref")
    error = log.column("/tool", "path_error") * 1000
    fig, (plane, ax) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1, 1.6]})
    on_path = np.isfinite(ref[:, 0]) if ref.size else np.zeros(0, dtype=bool)
    if on_path.any():
        keep = envelope(int(on_path.sum()), pos[on_path, 1])
        y, z = pos[on_path][keep, 1] * 1000, pos[on_path][keep, 2] * 1000
        plane.plot(ref[on_path, 1] * 1000, ref[on_path, 2] * 1000, color="tab:red", lw=2.0,
                   alpha=0.5, label="reference g(s)")  # fmt: skip
        plane.plot(y, z, color="tab:blue", lw=0.9, label="tool")
        plane.legend(fontsize=8, loc=quiet_place(plane, 2))
    plane.set_aspect("equal", adjustable="datalim")
    plane.set_xlabel("y [mm] (surface frame)")
    plane.set_ylabel("z [mm]")
    plane.grid(alpha=0.3)
    positive = np.where(error > 0, error, np.nan)
    time_axes(ax, log, "/tool", [(positive, {"color": "tab:blue", "lw": 1.0})], "path error [mm]")
    if np.isfinite(positive).any():  # six decades below the worst: a nanometre is noise
        ax.set_yscale("log")
        top = float(np.nanmax(positive))
        ax.set_ylim(max(float(np.nanmin(positive)), top * 1e-6) / 2, top * 2)
    save_with_margins(fig, path, wspace=0.25)


def cycle_bins(cycle: np.ndarray, budget: float, count: int = 60) -> np.ndarray:
    """Log-spaced histogram edges from the shortest cycle to the longest or the budget
    [µs]: a cycle a hundred times the median does not squeeze the rest into one bar."""
    low, high = float(cycle.min()), max(float(cycle.max()), budget)
    return np.geomspace(low, high * 1.0001, count) if high > low else np.array([low, low + 1])


def compute_time_figure(log: RunLog, path: Path, budget: float) -> None:
    """Per-cycle compute time (the cycle and its parts: model, constraints, solve) and its
    histogram, both on log axes: the bulk of the cycles and their rare outliers (a
    preempted cycle is a hundred times the median) show on the same picture."""
    plt = pyplot()
    t = log.column("/solver", "t")
    parts = {k: log.column("/solver", f"{k}_time") * 1e6 for k in ("model", "constraints", "solve")}
    cycle = log.column("/solver", "cycle_time") * 1e6
    fig, (ax, hx) = plt.subplots(1, 2, figsize=(10, 3.4), gridspec_kw={"width_ratios": [3, 1]})
    finite = cycle[np.isfinite(cycle) & (cycle > 0)]
    if finite.size:
        keep = envelope(t.size, cycle)
        ax.plot(t[keep], cycle[keep], color="k", lw=0.7, label="cycle")
        for (name, values), colour in zip(parts.items(), ("tab:blue", "tab:orange", "tab:green"),
                                          strict=True):  # fmt: skip
            kept = envelope(t.size, values)
            ax.plot(t[kept], np.where(values[kept] > 0, values[kept], np.nan), color=colour,
                    lw=0.6, alpha=0.8, label=name)  # fmt: skip
        ax.axhline(budget * 1e6, color="tab:red", ls="--", lw=1.0, label="cycle budget")
        ax.set_yscale("log")
        ax.set_title(
            f"median {np.median(finite):.0f} µs, p99 {np.percentile(finite, 99):.0f} µs "
            f"(budget {budget * 1e6:.0f} µs)",
            fontsize=9,
        )
        hx.hist(finite, bins=cycle_bins(finite, budget * 1e6), histtype="stepfilled",
                color="tab:blue", alpha=0.8)  # fmt: skip
        hx.set_xscale("log")
        hx.set_yscale("log")
        hx.axvline(float(np.median(finite)), color="k", lw=1, label="median")
        hx.axvline(float(np.percentile(finite, 99)), color="tab:orange", lw=1, label="p99")
        hx.axvline(budget * 1e6, color="tab:red", ls="--", lw=1.0)
        hx.legend(fontsize=8)
        ax.legend(loc="upper right", fontsize=7, ncol=5)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("compute time [µs]")
    ax.grid(alpha=0.3, which="both")
    hx.set_xlabel("cycle time [µs]")
    hx.set_ylabel("cycles")
    save_with_margins(fig, path, wspace=0.25)


def tangential_force_figure(log: RunLog, path: Path) -> bool:
    """Estimated force along the surface's y and z (cf. Fig. 7.4, 7.7); False if none."""
    tangential = log.matrix("/force", "tangential")
    if not tangential.size or not np.isfinite(tangential).any():
        return False
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 3.2))
    series: list[Series] = [
        (tangential[:, 0], {"color": "tab:olive", "lw": 1.0, "label": "f_y (estimate)"}),
        (tangential[:, 1], {"color": "tab:green", "lw": 1.0, "label": "f_z (estimate)"}),
    ]
    time_axes(ax, log, "/force", series, "tangential force [N]")
    save_with_margins(fig, path)
    return True


def tracking_figure(log: RunLog, path: Path) -> bool:
    """What a plant that does not follow the command exactly did (the MuJoCo plant): the
    joints' largest error to the reference [mrad] and the tool's yield along the normal
    in contact [mm], with the force that is at K_amb (5.6); False on the kinematic plant."""
    peak = log.column("/tracking", "peak")
    if not peak.size:
        return False
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5.2), sharex=True)
    error = [(1000 * peak, {"color": "tab:purple", "lw": 1.0, "label": "max |q − q_ref|"})]
    time_axes(top, log, "/tracking", error, "joint tracking error [mrad]")
    top.set_xlabel("")
    yielded = [(1000 * normal_yield(log), {"color": "tab:brown", "lw": 1.0})]
    time_axes(bottom, log, "/force", yielded, "yield along the normal [mm]\n(< 0: shallower)")
    stiffness = log.task.get("scene", {}).get("surface", {}).get("stiffness")
    if stiffness:
        k = float(stiffness) / 1000.0  # N per mm
        right = bottom.secondary_yaxis("right", functions=(lambda x: k * x, lambda f: f / k))
        right.set_ylabel(f"K_amb × yield [N] (K_amb = {float(stiffness):g} N/m)")
    save_with_margins(fig, path, right=0.9 if stiffness else 0.2)
    return True


def _has_force(log: RunLog) -> bool:
    f = np.concatenate([log.column("/force", "measured"), log.column("/force", "true")])
    return bool(np.any(np.abs(f[np.isfinite(f)]) > 0))


def _has_path(log: RunLog) -> bool:
    return bool(log.column("/path", "t").size)


def all_figures(
    log: RunLog,
    out_dir: Path,
    budget: float,
    fork: bool = False,
    meanwhile: Callable[[], None] | None = None,
) -> list[tuple[str, str]]:
    """Write the figures that apply to the run (no force, no path: no such figure);
    returns (file name, caption) pairs. ``fork``: two at a time, ``meanwhile`` done while
    the first are drawn (``report.parallel``)."""

    def when(applies: Callable[[RunLog], bool], draw: Callable[[RunLog, Path], None]) -> Draw:
        def drawn(log: RunLog, path: Path) -> bool:
            if not applies(log):
                return False
            draw(log, path)
            return True

        return drawn

    def compute_time(log: RunLog, path: Path) -> bool:
        compute_time_figure(log, path, budget)
        return True

    figures: list[tuple[str, str, Draw]] = [
        (
            "force.png",
            "Normal force with reference and bounds (cf. Fig. 5.4, 5.8); with sensing: "
            "observer, the estimate the controller used and the true force.",
            when(_has_force, force_figure),
        ),
        (
            "normal_position.png",
            "Tool position along the surface normal, with its reference where a phase controls "
            "it; in force-controlled phases, the penetration and the force it means at K_amb "
            "(on a wavy or tilted surface, the true force over K_amb beside it) "
            "(cf. Fig. 5.3, 5.7).",
            when(_has_path, normal_position_figure),
        ),
        (
            "path_speed.png",
            "Speed along the path |G| ṡ [mm/s] against the planner's and its limit |G| ṡ_max "
            "(ṡ_max as declared: m/s on a segment, rad/s on a circle), and the gap to the plan.",
            when(_has_path, path_speed_figure),
        ),
        (
            "path_plane.png",
            "The tool's path in the surface plane against the reference g(s), and the path "
            "error against time.",
            when(_has_path, path_plane_figure),
        ),
        (
            "force_tangential.png",
            "Estimated tangential force in the surface frame (cf. Fig. 7.4, 7.7).",
            tangential_force_figure,
        ),
        (
            "plant_tracking.png",
            "What the plant did that was not commanded: the joints' largest error to the "
            "reference they were sent (the command integrated exactly, 2.2–2.3), and the "
            "tool's true penetration less the surface's own height and its commanded depth, "
            "in contact, with the force "
            "that is at K_amb (5.6): a force-controlled phase makes up for it by pressing "
            "the reference deeper; what it leaves shows in the force error.",
            tracking_figure,
        ),
        (
            "stiffness_estimate.png",
            "The contact's stiffness estimated online (constraints.stiffness): K̂ with its "
            "±3σ interval against the true stiffness (the true force over the true "
            "penetration, 5.6), and the force row's δ1 with the worst pole radius of the "
            "force loop (4.27) over the interval.",
            estimate_figure,
        ),
        (
            "compute_time.png",
            "Compute time per cycle and its parts (model, constraints incl. planner, solve), "
            "log axes, with the cycle budget.",
            compute_time,
        ),
    ]
    drawn = draw_all(log, out_dir, [(name, draw) for name, _, draw in figures], fork, meanwhile)
    return [(name, text) for (name, text, _), done in zip(figures, drawn, strict=True) if done]
