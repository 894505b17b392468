"""The thesis' findings: what each claims, the sweeps that test it, and the verdict.

Each finding names its figures, states the claim, declares its studies (a shipped task,
fixed overrides, axes: one sweep each) and judges the evidence with orderings and ratios
measured on the runs, never with numbers copied from the thesis. ``--quick`` shortens the
paths (a quarter of the circle), never the parameters.
"""

from __future__ import annotations

from typing import Any

from forcectl.reproduce import judges, thesis
from forcectl.reproduce.evidence import Finding, Study
from forcectl.reproduce.judges import SEGMENT, SEGMENT_SPEED, TILT_DEG, WAVY

TILT = f"scene.orientation_error={{z_deg: {TILT_DEG}}}"
D1_REF = "phases.wipe.force.delta1"
K_REF = "phases.wipe.force.stiffness"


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
                        "phases.wipe.force_bounds.delta1",
                        (0.03, 0.3),
                        ("δ1 0.03 s", "δ1 0.3 s"),
                    ),
                ),
            ),
        ),
        judges.soth1,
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
        judges.soth2,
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
        judges.stiffness,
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
        judges.estimate,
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
                        "phases.wipe.path_limits.sd_max",
                        (0.2, 0.1, 0.05),
                        ("sd_max 0.2", "sd_max 0.1", "sd_max 0.05"),
                    ),
                ),
            ),
        ),
        judges.speed,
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
        judges.tilt,
    ),
    Finding(
        "stability",
        "Stability of the force loop",
        "Fig. 4.2–4.6",
        "At R = 1 the loop is stable exactly for G > 1, with poles −1 and 1/2 at G = 1 (4.28); "
        "F has unit static gain (4.29); |S| reaches 60 dB at Nyquist for K_amb = 1000 N/m, "
        "G = 25, R = 1 (Fig. 4.6).",
        (),
        judges.stability,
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
        judges.sensorless,
    ),
)
