"""``friction.yaml``, ``identify.json``, ``report.md`` and figures of ``identify-friction``.

The table in the shape of Table 7.1, the error histogram and error against velocity
(Fig. 6.2), measured against reconstructed torque (Fig. 6.3).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from forcectl.estimation.friction import FrictionModel, save_friction
from forcectl.estimation.identification import FrictionFit
from forcectl.identify.workflow import Identification
from forcectl.report.document import Document, fmt
from forcectl.report.plotting import pyplot, save_figure

TABLE_HEADER = ["joint", "2σ [%]", "d_p [N·m·s/rad]", "tc_p [N·m]", "d_n [N·m·s/rad]", "tc_n [N·m]"]
PARAMETERS = ("d_p", "tc_p", "d_n", "tc_n")
"""The parameters of (6.11) per joint, in ``FrictionModel.theta``'s column order."""


def _table(fit: FrictionFit) -> list[list[str]]:
    return [
        [name, f"{100 * s:.4f}", *(f"{v:.4f}" for v in row)]
        for name, s, row in zip(fit.model.joints, fit.two_sigma, fit.model.theta, strict=True)
    ]


def _error_figure(ident: Identification, path: Path) -> None:
    """Fig. 6.2 per joint: histogram of ε_rel (6.13), and ε_rel against q̇."""
    plt = pyplot()
    fit, n = ident.fit, len(ident.fit.model.joints)
    fig, axes = plt.subplots(n, 2, figsize=(9, 1.6 * n), squeeze=False)
    for i, name in enumerate(fit.model.joints):
        e = 100 * fit.error[:, i]
        axes[i, 0].hist(e, bins=60, color="tab:blue")
        axes[i, 0].set_ylabel(name, fontsize=7)
        axes[i, 1].plot(ident.qd[:, i], e, ".", ms=1, color="tab:blue")
        for ax in axes[i]:
            ax.tick_params(labelsize=6)
            ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("ε_rel [% of τ_max] (6.13)")
    axes[-1, 1].set_xlabel("q̇ [rad/s]")
    save_figure(fig, path)


def _reconstruction_figure(ident: Identification, path: Path, joint: int) -> None:
    """Fig. 6.3: measured and reconstructed torque of one joint, with its velocity."""
    plt = pyplot()
    fit = ident.fit
    stretch = ident.t <= ident.t[0] + 10.0  # the first 10 s
    t = ident.t[stretch] - ident.t[0]
    fig, ax = plt.subplots(figsize=(9, 3.4))
    ax.plot(t, ident.tau[stretch, joint], color="tab:blue", lw=1, label="τ measured")
    ax.plot(t, fit.tau_model[stretch, joint], color="tab:green", lw=1, label="τ reconstructed")
    ax.set_xlabel("t − t₀ [s] (t₀: the first sample used)")
    ax.set_ylabel(f"{fit.model.joints[joint]} torque [N·m]")
    twin = ax.twinx()
    twin.plot(t, ident.qd[stretch, joint], color="tab:red", lw=0.8, label="q̇")
    twin.set_ylabel("q̇ [rad/s]")
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    ax.legend(handles=handles, loc="upper left", fontsize=8)  # both axes' lines
    ax.grid(alpha=0.3)
    save_figure(fig, path)


TRUTH_HEADER = ["joint", *(f"{p} true / fitted (error)" for p in PARAMETERS)]


def truth_rows(fitted: FrictionModel, truth: FrictionModel) -> list[list[str]]:
    rows = []
    for i, name in enumerate(fitted.joints):
        cells = [name]
        for true, got in zip(truth.theta[i], fitted.theta[i], strict=True):
            error = f"{100 * (got - true) / abs(true):+.2f} %" if true else "–"
            cells.append(f"{true:.4f} / {got:.4f} ({error})")
        rows.append(cells)
    return rows


def _data(ident: Identification) -> dict[str, Any]:
    """What ``identify.json`` holds."""
    fit = ident.fit
    return {
        "log": str(ident.log),
        "robot": str(ident.robot),
        "accelerations": ident.accelerations,
        "samples": len(ident.t),
        "deadzone_weighted": fit.deadzone,
        "true_friction": None
        if ident.truth is None
        else {
            n: dict(zip(PARAMETERS, map(float, ident.truth.theta[i]), strict=True))
            for i, n in enumerate(ident.truth.joints)
        },
        "joints": {
            name: {
                "two_sigma": float(fit.two_sigma[i]),
                **dict(zip(PARAMETERS, map(float, fit.model.theta[i]), strict=True)),
                "std_error": [float(v) for v in fit.std_error[i]],
                "samples_pos_neg_band": list(fit.samples[name]),
            }
            for i, name in enumerate(fit.model.joints)
        },
    }


def write_identification(
    ident: Identification, out_dir: Path, extra: Path | None
) -> list[list[str]]:
    """``friction.yaml``, ``identify.json``, ``report.md`` and figures; returns the table.
    ``extra`` (``--out``) is written last, once everything else succeeded."""
    fit = ident.fit
    header = (
        f"identified by forcectl identify-friction from {ident.log}\n"
        f"robot {ident.robot}; accelerations {ident.accelerations}; "
        f"weighted deadzone (6.16) {100 * fit.deadzone:.4f} %"
    )
    save_friction(fit.model, out_dir / "friction.yaml", header)
    joint = 1 if len(fit.model.joints) > 1 else 0  # the thesis shows joint 2
    _error_figure(ident, out_dir / "error.png")
    _reconstruction_figure(ident, out_dir / "reconstruction.png", joint)
    rows = _table(fit)
    doc = Document("forcectl identify-friction")
    doc.bullets(
        [
            f"log: `{ident.log}` ({len(ident.t)} samples, accelerations {ident.accelerations})",
            f"robot: `{ident.robot}`",
            f"weighted deadzone (6.16): **{100 * fit.deadzone:.4f} %**",
            "friction file: `friction.yaml`" + (f", also written to `{extra}`" if extra else ""),
            *([f"fitted to part of the log only: {ident.log_note}"] if ident.log_note else []),
        ]
    )
    doc.section("Friction model (6.11), in the shape of Table 7.1")
    doc.table(TABLE_HEADER, rows)
    doc.paragraph(
        "Standard errors of the parameters (a parameter whose error is not small against its "
        "value was not excited by the motions: more speed, more samples):"
    )
    doc.table(
        ["joint", *PARAMETERS],
        [
            [name, *(fmt(v, digits=2) for v in fit.std_error[i])]
            for i, name in enumerate(fit.model.joints)
        ],
    )
    if ident.truth is not None:
        doc.section("Against the simulator's true friction (recorded in the log)")
        doc.table(TRUTH_HEADER, truth_rows(fit.model, ident.truth))
        doc.paragraph(
            "Relative error of each parameter, fitted against true; a parameter the motions "
            "did not excite (a large standard error above) may be far off without harm."
        )
    doc.section("Figures")
    doc.figure(
        "error.png",
        "Relative error (6.13) per joint: histogram, and against velocity (cf. Fig. 6.2).",
    )
    doc.figure(
        "reconstruction.png",
        f"Measured and reconstructed torque of {fit.model.joints[joint]} (cf. Fig. 6.3).",
    )
    doc.write(out_dir, "identify.json", _data(ident))
    if extra is not None:
        save_friction(fit.model, extra, header)
    return rows
