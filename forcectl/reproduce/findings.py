"""The thesis' findings: what each claims, the sweeps that test it, and the verdict.

Each finding names its figures, states the claim, declares its studies (a shipped task,
fixed overrides, axes: one sweep each) and judges the evidence with orderings and ratios
measured on the runs, never with numbers copied from the thesis. ``--quick`` shortens the
paths (a quarter of the circle), never the parameters.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from forcectl.analysis.force_loop import LoopAnalysis, f_polynomials, frequency_response
from forcectl.analysis.stability import force_loop_poles
from forcectl.estimation.conditioning import weighted_deadzone
from forcectl.recording.reader import RunLog
from forcectl.reproduce import thesis

WAVY = {"amplitude": 0.005, "k": 2}
"""The waviness of (5.24–5.25)."""
TILT_DEG = -10.0
"""The surface orientation error of ch. 8 (a negative rotation about its z axis; the thesis
does not print the angle)."""
SEGMENT = {"length": 0.1, "passes": 2, "axis": "y"}
SEGMENT_SPEED = (0.01, 0.05)
"""ṡ_max [m/s], s̈_max [m/s²] on the segment: δs = 0.2 s as (8.11)."""
QUICK_TURNS = "phases.wipe.path.circle.turns=0.25"
TILT = f"scene.orientation_error={{z_deg: {TILT_DEG}}}"
D1_REF = "phases.wipe.stack.3.force.delta1"
K_REF = "phases.wipe.stack.3.force.stiffness"


@dataclass(frozen=True)
class Study:
    """One sweep: a shipped task, fixed overrides, axes ``(key, values, labels)``."""

    name: str
    task: str
    fixed: tuple[str, ...] = ()
    axes: tuple[tuple[str, tuple[Any, ...], tuple[str, ...]], ...] = ()
    quick: tuple[str, ...] = (QUICK_TURNS,)
    """Overrides that make the study CI-sized."""
    mode: str = "product"


@dataclass
class Outcome:
    holds: bool | None
    """None: reported, not judged."""
    measured: list[str]
    note: str = ""
    figures: list[tuple[str, str]] = field(default_factory=list)
    """(path relative to the reproduction folder, caption)."""
    checks: dict[str, bool] = field(default_factory=dict)
    """Each ordering or ratio tested, by name (for tests and the JSON)."""


class Evidence:
    """The runs of the studies: ``metric(study, label, key)``, ``log(study, label)``."""

    def __init__(self, metrics: dict[str, dict[str, dict[str, Any]]], logs: Callable[..., RunLog]):
        self._metrics = metrics
        self._logs = logs

    def metric(self, study: str, label: str, key: str) -> float:
        value = self._metrics.get(study, {}).get(label, {}).get(key)
        return float(value) if isinstance(value, int | float) else math.nan

    def completed(self, study: str, label: str) -> bool:
        return self._metrics.get(study, {}).get(label, {}).get("outcome.status") == "completed"

    def log(self, study: str, label: str) -> RunLog:
        return self._logs(study, label)


Judge = Callable[[Evidence, bool], Outcome]


@dataclass(frozen=True)
class Finding:
    name: str
    title: str
    figures: str
    """The thesis' figures (and tables) it regenerates."""
    claim: str
    studies: tuple[Study, ...]
    judge: Judge


def _fmt(x: float, digits: int = 3) -> str:
    return "nan" if not math.isfinite(x) else f"{x:.{digits}g}"


# --- helpers on logs -----------------------------------------------------------------------


def wipe_force(log: RunLog, phase: str = "wipe") -> tuple[np.ndarray, np.ndarray]:
    """Time [s] and measured force [N] of a phase."""
    mask = np.array(log.strings("/force", "phase")) == phase
    return log.column("/force", "t")[mask], log.column("/force", "measured")[mask]


def chatter(f: np.ndarray, window: int = 125) -> int:
    """Reversals of the force's cycle-to-cycle change over the first ``window`` cycles of
    contact (0.5 s at 4 ms): a period-2 oscillation shows as one a cycle."""
    d = np.diff(f[:window])
    d = d[np.abs(d) > 1e-6]
    return int(np.sum(np.sign(d[1:]) != np.sign(d[:-1])))


def rise_time(t: np.ndarray, f: np.ndarray, target: float) -> float:
    """Time from the first sample until f first covers 90 % of the way to ``target`` [s]."""
    level = f[0] + 0.9 * (target - f[0])
    above = np.nonzero(f >= level)[0]
    return float(t[above[0]] - t[0]) if above.size else math.inf


def settle_time(t: np.ndarray, f: np.ndarray, target: float, band: float) -> float:
    """Time after the first sample until |f − target| stays within ``band`` [s]."""
    outside = np.nonzero(np.abs(f - target) > band)[0]
    if outside.size == 0:
        return 0.0
    if outside[-1] + 1 >= len(t):
        return math.inf
    return float(t[outside[-1] + 1] - t[0])


# --- the findings -------------------------------------------------------------------------


def _soth1(ev: Evidence, quick: bool) -> Outcome:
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
                f"{lab}: steady force mean {_fmt(m['steady_mean'], 4)} N, from "
                f"{_fmt(m['steady_min'], 4)} to {_fmt(m['steady_max'], 4)} N (bounds 1–5 N)"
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


def _soth2(ev: Evidence, quick: bool) -> Outcome:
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
        f"δ1 = {d} s: steady |e| flat {_fmt(flat[d])} N, wavy {_fmt(wavy[d])} N; e RMS wavy "
        f"{_fmt(rms_wavy[d])} N; settling (flat) {_fmt(settle[d])} s"
        for d in ("0.03", "0.3", "3")
    ]
    return Outcome(
        ordered and bad,
        measured,
        "Unacceptable: no settling within 10 s, or a steady error above 10 % of "
        "3 N on the wavy surface.",
        checks={"smaller δ1, smaller error on waviness": ordered, "δ1 = 3 s unacceptable": bad},
    )


def _stiffness(ev: Evidence, quick: bool) -> Outcome:
    amp, peak = {}, {}
    for k in ("1000", "10000"):
        lo = ev.metric("stiffness", f"K_amb {k}", "phases.wipe.force.steady_min")
        hi = ev.metric("stiffness", f"K_amb {k}", "phases.wipe.force.steady_max")
        amp[k] = hi - lo
        peak[k] = ev.metric("stiffness", f"K_amb {k}", "contact_peak")
    larger_osc = amp["10000"] > amp["1000"]
    larger_peak = peak["10000"] > peak["1000"]
    measured = [
        f"K = K_amb = {k} N/m: steady force range {_fmt(amp[k])} N, contact peak "
        f"{_fmt(peak[k], 4)} N"
        for k in ("1000", "10000")
    ]
    if amp["1000"] > 0:
        measured.append(f"oscillation ratio 10000/1000: {_fmt(amp['10000'] / amp['1000'])}")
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


def _estimate(ev: Evidence, quick: bool) -> Outcome:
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
                f"δ1 = {d} s, K = {r}·K_amb: rise (90 %) {_fmt(rise[d, r])} s, settling (2 %) "
                f"{_fmt(settle[d, r])} s, reversals in "
                f"the first 0.5 s {flips[d, r]}, pole magnitudes "
                f"{', '.join(_fmt(abs(p)) for p in poles)} ({kind})"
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
            f"force difference over the first 2 s {_fmt(gap)} N; pole magnitudes "
            f"{', '.join(_fmt(p) for p in pa)} against {', '.join(_fmt(p) for p in pb)}"
        )
    note = (
        "Why the product: with G = δ1/Ts and R = K/K_amb, (4.27) is z² + a1 z + a0 with "
        "a1 = −1 + 1/G + 1/(2GR) and a0 = 1/(2GR) − 1/G, so G·R = δ1 K/(Ts K_amb) fixes "
        "everything but the 1/G terms: the product is all that matters when δ1 ≫ Ts, and "
        "the 1/G = Ts/δ1 terms (0.13 at δ1 = 0.03 s) are what is left between two runs of "
        "the same product."
    )
    return Outcome(all(checks.values()), measured, note, checks=checks)


def _speed(ev: Evidence, quick: bool) -> Outcome:
    key = "phases.wipe.force.steady_mean_abs_error"
    errs = {v: ev.metric("speed", f"sd_max {v}", key) for v in ("0.2", "0.1", "0.05")}
    ordered = errs["0.05"] < errs["0.1"] < errs["0.2"]
    measured = [f"ṡ_max = {v} rad/s: steady |e| {_fmt(errs[v])} N" for v in errs]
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


def _tilt(ev: Evidence, quick: bool) -> Outcome:
    measured, checks = [], {}
    key = "phases.wipe.force.error_rms"
    circle = {lab: ev.metric("tilt_circle", lab, key) for lab in ("no limit", "dynamic limit")}
    ratio = circle["dynamic limit"] / circle["no limit"]
    checks["the dynamic limit lowers the force error (circle)"] = ratio < 1
    measured.append(
        f"circle on the surface rotated {TILT_DEG:g}° about z: e RMS {_fmt(circle['no limit'])} N "
        f"without, {_fmt(circle['dynamic limit'])} N with the dynamic limit: ratio "
        f"{_fmt(ratio)} (the thesis: about {thesis.DVL_ERROR_REDUCTION:g})"
    )
    seg = {lab: ev.metric("tilt_segment", lab, key) for lab in ("no limit", "dynamic limit")}
    seg_ratio = seg["dynamic limit"] / seg["no limit"]
    checks["the dynamic limit lowers the force error (segment)"] = seg_ratio < 1
    measured.append(
        f"segment: e RMS {_fmt(seg['no limit'])} N without, {_fmt(seg['dynamic limit'])} N "
        f"with the dynamic limit: ratio {_fmt(seg_ratio)}"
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
            f"segment at {1000 * v:g} mm/s: mean error per pass {_fmt(passes[0])} N and "
            f"{_fmt(passes[1])} N; the ramp response of S (4.30) predicts ±{_fmt(predicted)} N "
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
        f"with this run's peak error (≈ √2 × {_fmt(e0)} N RMS) that is a ratio of "
        f"{_fmt(quasi)}. The thesis' 50 % means α e0/f_ref ≈ 1, an error near 1.2 N at its "
        "unstated tilt and its K; the ratio here differs by the size of the error, not by "
        "the method."
    )
    return Outcome(all(checks.values()), measured, note, checks=checks)


def _stability(ev: Evidence, quick: bool) -> Outcome:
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
        + ", ".join(_fmt(g, 6) for g in gains),
        f"|S| at Nyquist, K_amb = 1000 N/m, G = 25, R = 1: {at_nyquist:.2f} dB",
    ]
    figures = [
        ("stability/roots_over_G.png", "Root contour over G at R = 1 (Fig. 4.2)."),
        ("stability/roots_over_R.png", "Root contour over R at G = 25 (Fig. 4.3)."),
        ("stability/stability_map.png", "Stability and bandwidth over (G, R) (Fig. 4.4–4.5)."),
        ("stability/bode_S.png", "Bode plot of S (Fig. 4.6)."),
    ]
    return Outcome(all(checks.values()), measured, "", figures, checks)


def _sensorless(ev: Evidence, quick: bool) -> Outcome:
    checks: dict[str, bool] = {}
    est = ev.metric("sensorless", "run", "phases.wipe.force.estimate_error_rms")
    true_err = ev.metric("sensorless", "run", "phases.wipe.force.true_steady_mean_abs_error")
    checks["the estimate follows the truth (RMS gap below 0.3 N)"] = est < 0.3
    measured = [
        f"wipe_circle_sensorless: estimate − truth RMS {_fmt(est)} N; true force's steady "
        f"|e| {_fmt(true_err)} N against 3 N"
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
            f"identify_friction: the worst excited parameter within {_fmt(100 * rel)} % of the "
            f"simulator's true friction (Baxter, magnitudes after Table 7.1); its weighted "
            f"deadzone {_fmt(100 * dz, 4)} %"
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


def _stack(delta1: float, sd_max: float, sdd_max: float, limit: bool) -> list[Any]:
    """SOTH2 (5.26), with the dynamic velocity limit right below the force reference."""
    levels: list[Any] = [
        ["joint_limits"],
        [
            {"force_bounds": {"lower": 1, "upper": 5, "delta1": delta1}},
            {"clik": {"rows": ["y", "z", "rx", "ry", "rz"]}},
        ],
        [{"path_limits": {"sd_max": sd_max, "sdd_max": sdd_max}}],
        [{"force": {"reference": 3, "delta1": delta1}}],
    ]
    if limit:
        p = thesis.DVL_PARAMETERS
        levels.append(
            [
                {
                    "dynamic_velocity_limit": {
                        "alpha": p["alpha"],
                        "filter": p["filter"],
                        "delta_s": sd_max / sdd_max,
                    }
                }
            ]
        )
    return [*levels, [{"path_tracking": {"qp": 0.01, "qv": 1}}], ["min_joint_velocity"]]


D1 = thesis.EXPERIMENT_DELTA1
FINDINGS: tuple[Finding, ...] = (
    Finding(
        "soth1",
        "SOTH1: force bounds and a normal position reference",
        "Fig. 5.3–5.6",
        "With force bounds above a position reference, the force settles on the bound that "
        "lets the position track best, with and without waviness, for δ1 = 0.03 and 0.3 s.",
        (
            Study(
                "soth1",
                "force_bounds_circle.yaml",
                axes=(
                    ("scene.waviness", (None, WAVY), ("flat", "wavy")),
                    (
                        "phases.wipe.stack.1.force_bounds.delta1",
                        (0.03, 0.3),
                        ("δ1 0.03 s", "δ1 0.3 s"),
                    ),
                ),
            ),
        ),
        _soth1,
    ),
    Finding(
        "soth2",
        "SOTH2: the force reference and δ1",
        "Fig. 5.7–5.10",
        "The smaller δ1 rejects waviness better; δ1 = 3 s is unacceptable.",
        (
            Study(
                "soth2",
                "wipe_circle.yaml",
                axes=(
                    ("scene.waviness", (None, WAVY), ("flat", "wavy")),
                    (D1_REF, (0.03, 0.3, 3.0), ("δ1 0.03 s", "δ1 0.3 s", "δ1 3 s")),
                ),
            ),
        ),
        _soth2,
    ),
    Finding(
        "stiffness",
        "Contact stiffness",
        "Fig. 5.11–5.12",
        "With waviness, a stiffer contact (K = K_amb = 10000 against 1000 N/m) gives a larger "
        "force oscillation and a larger contact peak.",
        (
            Study(
                "stiffness",
                "wipe_circle.yaml",
                (f"scene.waviness={WAVY}",),
                axes=(("scene.surface.stiffness", (1000, 10000), ("K_amb 1000", "K_amb 10000")),),
            ),
        ),
        _stiffness,
    ),
    Finding(
        "estimate",
        "The stiffness estimate K",
        "Fig. 5.13–5.16",
        "Under-estimating K (0.1 K_amb) is faster and may chatter; over-estimating (10 K_amb) "
        "is sluggish; how close the product δ1·K comes to being all that matters.",
        (
            Study(
                "estimate",
                "wipe_circle.yaml",
                axes=(
                    (D1_REF, (0.3, 0.03), ("δ1 0.3 s", "δ1 0.03 s")),
                    (K_REF, (100, 1000, 10000), ("K 0.1·K_amb", "K 1·K_amb", "K 10·K_amb")),
                ),
            ),
        ),
        _estimate,
    ),
    Finding(
        "speed",
        "Path speed",
        "Fig. 5.17",
        "With waviness, a lower ṡ_max (0.2, 0.1, 0.05 rad/s) tracks the force better; force "
        "is plotted against s, not time.",
        (
            Study(
                "speed",
                "wipe_circle.yaml",
                (f"scene.waviness={WAVY}", "phases.wipe.timeout=300"),  # 2π/0.05 = 126 s
                axes=(
                    (
                        "phases.wipe.stack.2.path_limits.sd_max",
                        (0.2, 0.1, 0.05),
                        ("sd_max 0.2", "sd_max 0.1", "sd_max 0.05"),
                    ),
                ),
            ),
        ),
        _speed,
    ),
    Finding(
        "tilt",
        "A surface orientation error and the dynamic velocity limit",
        "Fig. 8.2–8.7",
        "On a surface rotated about its z axis, the dynamic velocity limit (8.1–8.8) cuts the "
        "force error by about 50 %; on the back-and-forth segment the error is constant on "
        "each pass (a ramp disturbance, 4.30), of opposite sign there and back.",
        (
            Study(
                "tilt_circle",
                "wipe_circle.yaml",
                (TILT,),
                axes=(
                    (
                        "phases.wipe.stack",
                        (_stack(D1, 0.1, 0.5, False), _stack(D1, 0.1, 0.5, True)),
                        ("no limit", "dynamic limit"),
                    ),
                ),
            ),
            Study(
                "tilt_segment",
                "wipe_circle.yaml",
                (
                    TILT,
                    f"phases.wipe.path={{frame: surface, back_and_forth: {SEGMENT}}}",
                ),
                axes=(
                    (
                        "phases.wipe.stack",
                        (_stack(D1, *SEGMENT_SPEED, False), _stack(D1, *SEGMENT_SPEED, True)),
                        ("no limit", "dynamic limit"),
                    ),
                ),
                quick=(),
            ),
        ),
        _tilt,
    ),
    Finding(
        "stability",
        "Stability of the force loop",
        "Fig. 4.2–4.6",
        "At R = 1 the loop is stable exactly for G > 1, with poles −1 and 1/2 at G = 1 (4.28); "
        "F has unit static gain (4.29); |S| reaches 60 dB at Nyquist for K_amb = 1000 N/m, "
        "G = 25, R = 1 (Fig. 4.6).",
        (),
        _stability,
    ),
    Finding(
        "sensorless",
        "Sensorless force (ch. 6–7)",
        "Fig. 6.2–6.3, 7.3, Table 7.1, (7.2)",
        "The observer's estimate follows the true force; friction identified from unloaded "
        "motions; the weighted deadzone of (7.2).",
        (
            Study("sensorless", "wipe_circle_sensorless.yaml"),
            Study("identify", "identify_friction.yaml", quick=()),
        ),
        _sensorless,
    ),
)


def finding_names() -> list[str]:
    return [f.name for f in FINDINGS]
