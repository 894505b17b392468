"""How each finding of the thesis is judged: orderings and ratios measured on the runs,
never numbers copied from the thesis; each judge says what it measured and, where the
result differs from the thesis, why."""

from __future__ import annotations

import math

import numpy as np

from forcectl.estimation.conditioning import weighted_deadzone
from forcectl.recording.reader import RunLog
from forcectl.reproduce import thesis
from forcectl.reproduce.evidence import (
    Evidence,
    Outcome,
    chatter,
    fmt,
    rise_time,
    settle_time,
    wipe_force,
)
from forcectl.stability.force_loop import LoopAnalysis, f_polynomials, frequency_response
from forcectl.stability.poles import force_loop_poles

WAVY = {"amplitude": 0.005, "k": 2}
"""The waviness of (5.24–5.25)."""
TILT_DEG = -10.0
"""The surface orientation error of ch. 8 (a negative rotation about its z axis; the thesis
does not print the angle)."""
SEGMENT = {"length": 0.1, "passes": 2, "axis": "y"}
SEGMENT_SPEED = (0.01, 0.05)
"""ṡ_max [m/s], s̈_max [m/s²] on the segment: δs = 0.2 s as (8.11)."""


def soth1(ev: Evidence, quick: bool) -> Outcome:
    """The position reference (depth 0, the nominal plane) asks for no penetration, i.e.
    for less force than the bounds allow: on a flat surface the force sits on the lower
    bound (1 N). On a wavy one it rises above the bound where the surface comes towards
    the tool (there the position is tracked with the force inside the bounds) and returns
    to the bound where the surface recedes."""
    checks: dict[str, bool] = {}
    measured = []
    for w in ("flat", "wavy"):
        for d in ("0.03", "0.3"):
            lab = f"{w},δ1 {d} s"
            m = {
                k: ev.metric("soth1", lab, f"phases.wipe.force.{k}")
                for k in ("steady_mean", "steady_min", "steady_max")
            }
            if w == "flat":
                checks[f"{lab}: on the lower bound"] = abs(m["steady_mean"] - 1.0) < 0.05
            else:
                checks[f"{lab}: on the lower bound part of the way, above it elsewhere"] = (
                    m["steady_min"] < 1.05 and m["steady_max"] > 1.1
                )
            measured.append(
                f"{lab}: steady force mean {fmt(m['steady_mean'], 4)} N, from "
                f"{fmt(m['steady_min'], 4)} to {fmt(m['steady_max'], 4)} N (bounds 1–5 N)"
            )
    return Outcome(
        all(checks.values()),
        measured,
        "Within 0.05 N of 1 N counts as on the bound. Where the force dips below 1 N "
        "(δ1 = 0.3 s on the wavy surface) the bound itself is converging at its own rate "
        "δ1 (4.16–4.19 with Grönwall's lemma): bounds are met as a first-order approach, "
        "not instantly.",
        checks=checks,
    )


def soth2(ev: Evidence, quick: bool) -> Outcome:
    key = "phases.wipe.force.steady_mean_abs_error"
    rms = "phases.wipe.force.error_rms"
    wavy = {d: ev.metric("soth2", f"wavy,δ1 {d} s", key) for d in ("0.03", "0.3", "3")}
    flat = {d: ev.metric("soth2", f"flat,δ1 {d} s", key) for d in ("0.03", "0.3", "3")}
    rms_wavy = {d: ev.metric("soth2", f"wavy,δ1 {d} s", rms) for d in ("0.03", "0.3", "3")}
    settle = {
        d: ev.metric("soth2", f"flat,δ1 {d} s", "phases.wipe.force.settling_time")
        for d in ("0.03", "0.3", "3")
    }
    ordered = wavy["0.03"] < wavy["0.3"] < wavy["3"]
    # unacceptable: the 2 % band is not reached within the phase, or the steady error on
    # the wavy surface exceeds 10 % of the 3 N reference
    bad = not math.isfinite(settle["3"]) or settle["3"] > 10 or wavy["3"] > 0.3
    measured = [
        f"δ1 = {d} s: steady |e| flat {fmt(flat[d])} N, wavy {fmt(wavy[d])} N; e RMS wavy "
        f"{fmt(rms_wavy[d])} N; settling (flat) {fmt(settle[d])} s"
        for d in ("0.03", "0.3", "3")
    ]
    return Outcome(
        ordered and bad,
        measured,
        "Unacceptable: no settling within 10 s, or a steady error above 10 % of "
        "3 N on the wavy surface.",
        checks={"smaller δ1, smaller error on waviness": ordered, "δ1 = 3 s unacceptable": bad},
    )


def stiffness(ev: Evidence, quick: bool) -> Outcome:
    amp, peak = {}, {}
    for k in ("1000", "10000"):
        lo = ev.metric("stiffness", f"K_amb {k}", "phases.wipe.force.steady_min")
        hi = ev.metric("stiffness", f"K_amb {k}", "phases.wipe.force.steady_max")
        amp[k] = hi - lo
        peak[k] = ev.metric("stiffness", f"K_amb {k}", "contact_peak")
    larger_osc = amp["10000"] > amp["1000"]
    larger_peak = peak["10000"] > peak["1000"]
    measured = [
        f"K = K_amb = {k} N/m: steady force range {fmt(amp[k])} N, contact peak {fmt(peak[k], 4)} N"
        for k in ("1000", "10000")
    ]
    if amp["1000"] > 0:
        measured.append(f"oscillation ratio 10000/1000: {fmt(amp['10000'] / amp['1000'])}")
    return Outcome(
        larger_osc and larger_peak,
        measured,
        "A stiffer contact turns the same waviness (5 mm) into a ten times "
        "larger force disturbance (S = K_amb·…, 4.30).",
        checks={
            "stiffer: larger oscillation": larger_osc,
            "stiffer: larger contact peak": larger_peak,
        },
    )


def estimate(ev: Evidence, quick: bool) -> Outcome:
    measured: list[str] = []
    checks: dict[str, bool] = {}
    force: dict[tuple[str, str], np.ndarray] = {}
    settle: dict[tuple[str, str], float] = {}
    rise: dict[tuple[str, str], float] = {}
    flips: dict[tuple[str, str], int] = {}
    for d in ("0.3", "0.03"):
        for r in ("0.1", "1", "10"):
            t, f = wipe_force(ev.log("estimate", f"δ1 {d} s,K {r}·K_amb"))
            force[d, r] = f
            settle[d, r] = settle_time(t, f, 3.0, 0.06)
            rise[d, r] = rise_time(t, f, 3.0)
            flips[d, r] = chatter(f)
            poles = force_loop_poles(float(d) / 0.004, float(r))
            kind = "complex" if np.any(np.abs(poles.imag) > 1e-12) else "real"
            measured.append(
                f"δ1 = {d} s, K = {r}·K_amb: rise (90 %) {fmt(rise[d, r])} s, settling (2 %) "
                f"{fmt(settle[d, r])} s, reversals in "
                f"the first 0.5 s {flips[d, r]}, pole magnitudes "
                f"{', '.join(fmt(abs(p)) for p in poles)} ({kind})"
            )
    for d in ("0.3", "0.03"):
        checks[f"δ1 {d} s: under-estimated K rises faster"] = rise[d, "0.1"] < rise[d, "1"]
        checks[f"δ1 {d} s: over-estimated K settles slower"] = settle[d, "10"] > settle[d, "1"]
    checks["under-estimation chatters at δ1 = 0.03 s"] = flips["0.03", "0.1"] > flips["0.03", "1"]
    # the product δ1·K: (0.3 s, 0.1 K_amb) against (0.03 s, K_amb), and (0.3, 1) vs (0.03, 10)
    for (d1, r1), (d2, r2) in ((("0.3", "0.1"), ("0.03", "1")), (("0.3", "1"), ("0.03", "10"))):
        fa, fb = force[d1, r1], force[d2, r2]
        n = min(len(fa), len(fb), 500)
        gap = float(np.max(np.abs(fa[:n] - fb[:n])))
        Ga, Gb = float(d1) / 0.004, float(d2) / 0.004
        pa, pb = (
            np.sort(np.abs(force_loop_poles(Ga, float(r1)))),
            np.sort(np.abs(force_loop_poles(Gb, float(r2)))),
        )
        measured.append(
            f"same δ1·K: (δ1 {d1} s, K {r1}·K_amb) against ({d2} s, {r2}·K_amb): largest "
            f"force difference over the first 2 s {fmt(gap)} N; pole magnitudes "
            f"{', '.join(fmt(p) for p in pa)} against {', '.join(fmt(p) for p in pb)}"
        )
    note = (
        "Why the product: with G = δ1/Ts and R = K/K_amb, (4.27) is z² + a1 z + a0 with "
        "a1 = −1 + 1/G + 1/(2GR) and a0 = 1/(2GR) − 1/G, so G·R = δ1 K/(Ts K_amb) fixes "
        "everything but the 1/G terms: the product is all that matters when δ1 ≫ Ts, and "
        "the 1/G = Ts/δ1 terms (0.13 at δ1 = 0.03 s) are what is left between two runs of "
        "the same product."
    )
    return Outcome(all(checks.values()), measured, note, checks=checks)


def speed(ev: Evidence, quick: bool) -> Outcome:
    key = "phases.wipe.force.steady_mean_abs_error"
    errs = {v: ev.metric("speed", f"sd_max {v}", key) for v in ("0.2", "0.1", "0.05")}
    ordered = errs["0.05"] < errs["0.1"] < errs["0.2"]
    measured = [f"ṡ_max = {v} rad/s: steady |e| {fmt(errs[v])} N" for v in errs]
    return Outcome(
        ordered,
        measured,
        "The waviness is a function of s: at a lower ṡ it reaches the loop at a "
        "lower frequency, where S (4.30) attenuates more.",
        checks={"slower is better": ordered},
    )


def _segment_passes(log: RunLog) -> list[float]:
    """Mean force error [N] over the constant-speed part of each pass of the segment."""
    _, f = wipe_force(log)
    mask = np.array(log.strings("/path", "phase")) == "wipe"
    sd = log.column("/path", "sd")[mask]
    s = log.column("/path", "s")[mask]
    n = min(len(f), len(sd))
    f, sd, s = f[:n], sd[:n], s[:n]
    length = float(SEGMENT["length"])  # type: ignore[arg-type]
    cruise = sd > 0.98 * np.max(sd)
    out = []
    for i in range(int(SEGMENT["passes"])):  # type: ignore[call-overload]
        on = cruise & (s >= i * length) & (s < (i + 1) * length)
        if np.count_nonzero(on) > 50:
            part = f[on][len(f[on]) // 2 :]  # after the transient of the pass
            out.append(float(np.mean(part) - 3.0))
    return out


def _with_and_without(ev: Evidence, study: str) -> tuple[dict[str, float], float]:
    """A tilt study's e RMS without and with the dynamic limit, and their ratio."""
    key = "phases.wipe.force.error_rms"
    errors = {lab: ev.metric(study, lab, key) for lab in ("no limit", "dynamic limit")}
    return errors, errors["dynamic limit"] / errors["no limit"]


def tilt(ev: Evidence, quick: bool) -> Outcome:
    measured, checks = [], {}
    circle, ratio = _with_and_without(ev, "tilt_circle")
    checks["the dynamic limit lowers the force error (circle)"] = ratio < 1
    measured.append(
        f"circle on the surface rotated {TILT_DEG:g}° about z: e RMS {fmt(circle['no limit'])} N "
        f"without, {fmt(circle['dynamic limit'])} N with the dynamic limit: ratio "
        f"{fmt(ratio)} (the thesis: about {thesis.DVL_ERROR_REDUCTION:g})"
    )
    seg, seg_ratio = _with_and_without(ev, "tilt_segment")
    checks["the dynamic limit lowers the force error (segment)"] = seg_ratio < 1
    measured.append(
        f"segment: e RMS {fmt(seg['no limit'])} N without, {fmt(seg['dynamic limit'])} N "
        f"with the dynamic limit: ratio {fmt(seg_ratio)}"
    )
    passes = _segment_passes(ev.log("tilt_segment", "no limit"))
    v = SEGMENT_SPEED[0]
    loop = LoopAnalysis.of(thesis.EXPERIMENT_DELTA1 / 0.004, 1.0, 0.004, 1000.0)
    predicted = loop.ramp_error(v * math.sin(math.radians(abs(TILT_DEG))))
    if len(passes) == 2:
        constant = all(abs(abs(p) - predicted) < 0.1 * predicted for p in passes)
        opposite = passes[0] * passes[1] < 0
        checks["constant error on each pass, K(δ1+Ts)v sin θ (4.30)"] = constant
        checks["opposite signs there and back"] = opposite
        measured.append(
            f"segment at {1000 * v:g} mm/s: mean error per pass {fmt(passes[0])} N and "
            f"{fmt(passes[1])} N; the ramp response of S (4.30) predicts ±{fmt(predicted)} N "
            f"= K (δ1 + Ts) v sin|θ|"
        )
    else:
        checks["constant error on each pass, K(δ1+Ts)v sin θ (4.30)"] = False
    e0 = circle["no limit"]
    alpha = thesis.DVL_PARAMETERS["alpha"]
    quasi = 1.0 / (1.0 + alpha * e0 * math.sqrt(2) / 3.0)
    note = (
        "How much the limit can take off: where the error follows the speed (e ∝ ṡ) and the "
        "limit sets ṡ/ṡ_max = 1 − α|e|/f_ref (8.1), the error falls to e0/(1 + α e0/f_ref): "
        f"with this run's peak error (≈ √2 × {fmt(e0)} N RMS) that is a ratio of "
        f"{fmt(quasi)}. The thesis' 50 % means α e0/f_ref ≈ 1, an error near 1.2 N at its "
        "unstated tilt and its K; the ratio here differs by the size of the error, not by "
        "the method."
    )
    return Outcome(all(checks.values()), measured, note, checks=checks)


def stability(ev: Evidence, quick: bool) -> Outcome:
    checks = {}
    checks["R = 1: unstable for G ≤ 1"] = all(
        np.max(np.abs(force_loop_poles(G, 1.0))) >= 1 - 1e-9 for G in (0.5, 0.9, 1.0)
    )
    checks["R = 1: stable for G > 1"] = all(
        np.max(np.abs(force_loop_poles(G, 1.0))) < 1 for G in (1.01, 2, 25, 1000)
    )
    p = np.sort(force_loop_poles(1.0, 1.0).real)
    checks["G = 1: poles −1 and 1/2 (4.28)"] = bool(np.allclose(p, [-1.0, 0.5]))
    gains = [LoopAnalysis.of(G, R).static_gain for G, R in ((2, 1), (25, 1), (25, 0.2), (75, 5))]
    checks["F(1) = 1 (4.29)"] = bool(np.allclose(gains, 1.0))
    num = 1000.0 * 2 * np.array([25.0, -24.0, -1.0])
    _, den = f_polynomials(25.0, 1.0)
    at_nyquist = 20 * math.log10(
        abs(frequency_response(num, den, np.array([math.pi / 0.004]), 0.004)[0])
    )
    checks["|S| ≈ 60 dB at Nyquist (Fig. 4.6)"] = abs(at_nyquist - 60.0) < 1.0
    measured = [
        f"G = 1, R = 1: poles {p[0]:.4g}, {p[1]:.4g}",
        "F(1) at (G, R) = (2, 1), (25, 1), (25, 0.2), (75, 5): "
        + ", ".join(fmt(g, 6) for g in gains),
        f"|S| at Nyquist, K_amb = 1000 N/m, G = 25, R = 1: {at_nyquist:.2f} dB",
    ]
    figures = [
        ("stability/roots_over_G.png", "Root contour over G at R = 1 (Fig. 4.2)."),
        ("stability/roots_over_R.png", "Root contour over R at G = 25 (Fig. 4.3)."),
        ("stability/stability_map.png", "Stability and bandwidth over (G, R) (Fig. 4.4–4.5)."),
        ("stability/bode_S.png", "Bode plot of S (Fig. 4.6)."),
    ]
    return Outcome(all(checks.values()), measured, "", figures, checks)


def sensorless(ev: Evidence, quick: bool) -> Outcome:
    checks: dict[str, bool] = {}
    est = ev.metric("sensorless", "run", "phases.wipe.force.estimate_error_rms")
    true_err = ev.metric("sensorless", "run", "phases.wipe.force.true_steady_mean_abs_error")
    checks["the estimate follows the truth (RMS gap below 0.3 N)"] = est < 0.3
    measured = [
        f"wipe_circle_sensorless: estimate − truth RMS {fmt(est)} N; true force's steady "
        f"|e| {fmt(true_err)} N against 3 N"
    ]
    column = thesis.TABLE_7_1[:, 0]
    computed = 100 * weighted_deadzone(column / 100)
    measured.append(
        f"deadzone (7.2) from Table 7.1's 2σ column: {computed:.4f} %; printed "
        f"{thesis.PRINTED_DEADZONE:.4f} %"
    )
    rel = ev.metric("identify", "run", "identification.excited_max_rel_error")
    dz = ev.metric("identify", "run", "identification.deadzone_weighted")
    checks["identified friction within 5 % of the truth (excited parameters)"] = (
        math.isfinite(rel) and rel < 0.05
    )
    if not math.isfinite(rel):
        measured.append("identify_friction: the identification did not give a result")
    else:
        measured.append(
            f"identify_friction: the worst excited parameter within {fmt(100 * rel)} % of the "
            f"simulator's true friction (Baxter, magnitudes after Table 7.1); its weighted "
            f"deadzone {fmt(100 * dz, 4)} %"
        )
    figures = [
        (
            "sensorless/runs/run/force.png",
            "The observer's estimate and the true force (cf. Fig. 7.3).",
        ),
        ("identify/identification/error.png", "Identification error per joint (cf. Fig. 6.2)."),
        (
            "identify/identification/reconstruction.png",
            "Measured and reconstructed torque (cf. Fig. 6.3).",
        ),
    ]
    note = (
        f"The printed {thesis.PRINTED_DEADZONE} % does not follow from Table 7.1's own 2σ "
        f"column, which gives {computed:.4f} % by (7.2): both are reported, the formula is "
        "what forcectl uses."
    )
    return Outcome(all(checks.values()), measured, note, figures, checks)
