"""``stability.json``, ``report.md`` and the figures of ``forcectl analyze stability``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.analyze import figures
from forcectl.analyze.workflow import (
    RAMP_RATE,
    Verdict,
    advice,
    bandwidth_text,
    poles_text,
    seconds_text,
    state_text,
)
from forcectl.report.document import Document
from forcectl.stability.force_loop import Tuning

HEADER = ["loop", "G", "R", "poles", "state", "F bandwidth", "F(1)", "ramp error [N per mm/s]"]
THESIS_G, THESIS_R, THESIS_K_AMB = 25.0, 1.0, 1000.0
"""The loop of Fig. 4.3 and 4.6."""


def rows(verdicts: list[Verdict]) -> list[list[str]]:
    out = []
    for v in verdicts:
        a, loop = v.analysis, v.loop
        exact = loop.thesis_form and v.stable
        out.append(
            [
                loop.name,
                f"{loop.G:.4g}",
                f"{loop.R:.4g}",
                poles_text(v.poles),
                state_text(v),
                bandwidth_text(v),
                f"{a.static_gain:.6g}" if exact else "–",
                f"{a.ramp_error(0.001):.4g}" if exact else "–",
            ]
        )
    return out


def _tuning_json(t: Tuning | None) -> dict[str, Any] | None:
    if t is None:
        return None
    return {
        "delta1": t.delta1,
        "K": t.K,
        "bandwidth_stiffest_hz": t.bandwidth_range[0],
        "bandwidth_softest_hz": t.bandwidth_range[1],
    }


def verdict_json(v: Verdict) -> dict[str, Any]:
    a, loop = v.analysis, v.loop
    exact = loop.thesis_form and v.stable
    return {
        "name": loop.name,
        "Ts": loop.Ts,
        "delta1": loop.delta1,
        "delta2": loop.delta2,
        "K": loop.K,
        "K_amb": loop.K_amb,
        "G": loop.G,
        "R": loop.R,
        "poles": [[float(p.real), float(p.imag)] for p in v.poles],
        "stable": v.stable,
        "real_poles": v.real,
        "spectral_radius": float(np.max(np.abs(v.poles))),
        "static_gain": a.static_gain if exact else None,
        "bandwidth_hz": a.bandwidth if exact else None,
        "nyquist_hz": a.nyquist,
        "step_disturbance_steady_error": 0.0 if exact else None,
        "ramp_error_per_m_per_s": a.ramp_error(1.0) if exact else None,
        "K_amb_range": list(v.K_amb_range),
        "robust_over_range": v.robust,
        "smallest_delta1_with_K": _tuning_json(v.with_K),
        "fastest_pair": _tuning_json(v.free),
        "advice": advice(v),
    }


@dataclass
class StabilityResult:
    out_dir: Path
    verdicts: list[Verdict]
    """One per loop."""
    header: list[str]
    rows: list[list[str]]
    data: dict[str, Any]
    """What ``stability.json`` holds."""


def write_stability(verdicts: list[Verdict], out_dir: Path, source: str) -> StabilityResult:
    """Write the folder: ``stability.json``, ``report.md`` and the figures."""
    Ts = verdicts[0].loop.Ts
    figures.root_contour(out_dir / "roots_over_G.png", "G", np.geomspace(0.5, 1000, 300), 1.0)
    figures.root_contour(out_dir / "roots_over_R.png", "R", np.geomspace(0.005, 100, 300), THESIS_G)
    marks = [(v.loop.G, v.loop.R, v.loop.name) for v in verdicts]
    figures.stability_map(out_dir / "stability_map.png", Ts, marks)
    figures.bode_s(out_dir / "bode_S.png", THESIS_G, THESIS_R, THESIS_K_AMB, Ts)
    exact = [(v.loop.name, v.analysis) for v in verdicts if v.loop.thesis_form and v.stable]
    figures.responses(out_dir / "responses.png", exact, RAMP_RATE)

    doc = Document("Force-loop stability (4.20–4.30)")
    doc.paragraph(
        f"Loops of {source}. With δ2 = Ts, G = δ1/Ts and R = K/K_amb (K the estimated "
        "stiffness, K_amb the contact's), the poles are the roots of (4.27); F (4.29) takes "
        "the force reference to the force, S (4.30) a displacement of the surface to it. "
        "The model is the thesis' (4.24–4.25): one cycle of delay, no sensor noise, no "
        "friction; a real robot asks for more margin (the experiments used δ1 = 0.583 s)."
    )
    table = rows(verdicts)
    doc.table(HEADER, table)
    doc.bullets(
        [
            "F(1) = 1: no static error for a constant reference (4.29). A step of the surface "
            "is rejected: S(1) = 0 (4.30). A surface moving at v leaves the constant error "
            "K (δ1 + Ts) v (final value of S on a ramp): the last column, per mm/s.",
            *(f"{v.loop.name}: {advice(v)}." for v in verdicts),
        ]
    )
    doc.paragraph(
        "Well behaved means stable, real poles and a step response of F that rises to the "
        "reference without overshoot (no contact peak, no chatter), checked at 9 stiffnesses "
        "spread over the range. The smallest δ1 is the fastest loop; with K free, each δ1 "
        "gets the smallest K that keeps it well behaved, and the pair with the highest "
        "worst-case bandwidth is named "
        f"(δ1 on a grid of 120 values from 1.05 Ts to 2000 Ts; Ts = {seconds_text(Ts)})."
    )
    doc.figure(
        "responses.png",
        "Responses of each stable loop: reference step, surface step, "
        "surface ramp (dashed: the predicted constant error).",
    )
    doc.figure(
        "roots_over_G.png",
        "Root contour over G at R = 1 (cf. Fig. 4.2): always real, "
        "inside the unit circle for G > 1; −1 and 1/2 at G = 1 (4.28).",
    )
    doc.figure(
        "roots_over_R.png",
        "Root contour over R at G = 25 (cf. Fig. 4.3): an "
        "underestimated K gives complex poles, then instability.",
    )
    doc.figure(
        "stability_map.png",
        "Stability, complex poles and bandwidth over (G, R) "
        "(cf. Fig. 4.4–4.5); the analysed loops are marked.",
    )
    doc.figure(
        "bode_S.png",
        "Bode plot of S for K_amb = 1000 N/m, G = 25, R = 1 (cf. Fig. "
        "4.6): steps rejected (|S| → 0 at ω → 0), about 60 dB at Nyquist.",
    )
    data = {"source": source, "loops": [verdict_json(v) for v in verdicts]}
    doc.write(out_dir, "stability.json", data)
    return StabilityResult(out_dir, verdicts, HEADER, table, data)
