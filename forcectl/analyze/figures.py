"""The stability figures in the style of Fig. 4.2–4.6, and the responses of one loop.

All from (4.27–4.30) with δ2 = Ts (``forcectl.stability.force_loop``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from forcectl.report.plotting import pyplot, save_figure
from forcectl.stability.force_loop import (
    LoopAnalysis,
    bandwidth,
    frequency_response,
    r_complex_bounds,
    s_polynomials,
    stability_bound,
)
from forcectl.stability.poles import force_loop_poles


def _unit_circle(ax: Any) -> None:
    theta = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(theta), np.sin(theta), color="0.6", lw=0.8)
    ax.set_aspect("equal")
    ax.axhline(0, color="0.85", lw=0.6)
    ax.axvline(0, color="0.85", lw=0.6)
    ax.set_xlabel("Re z")
    ax.set_ylabel("Im z")


def root_contour(path: Path, over: str, values: np.ndarray, fixed: float) -> None:
    """Poles of (4.27) as G varies at R = ``fixed`` (Fig. 4.2), or R at G = ``fixed``
    (Fig. 4.3), coloured by the varied parameter (log scale)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 4.8))
    _unit_circle(ax)
    poles = np.array(
        [force_loop_poles(v, fixed) if over == "G" else force_loop_poles(fixed, v) for v in values]
    )
    colour = np.log10(values)
    for k in range(poles.shape[1]):
        points = ax.scatter(
            poles[:, k].real, poles[:, k].imag, c=colour, cmap="viridis", s=6, zorder=3
        )
    bar = fig.colorbar(points, ax=ax)
    bar.set_label(f"log10 {over}")
    other = "R" if over == "G" else "G"
    ax.set_title(f"poles of (4.27) over {over}, {other} = {fixed:g}", fontsize=10)
    lim = max(1.2, float(np.max(np.abs(poles))) * 1.05)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    save_figure(fig, path)


def stability_map(path: Path, Ts: float, marks: list[tuple[float, float, str]]) -> None:
    """Over the (G, R) plane: where the loop is unstable, where its poles are complex, and
    F's bandwidth where it is stable (Fig. 4.4–4.5); ``marks`` are the analysed loops."""
    plt = pyplot()
    G = np.geomspace(0.5, 1000, 90)
    R = np.geomspace(1e-4, 100, 100)
    band = np.full((len(R), len(G)), np.nan)
    for j, g in enumerate(G):
        for i, r in enumerate(R):
            loop = LoopAnalysis.of(float(g), float(r), Ts)
            if loop.stable:
                b = bandwidth(float(g), float(r), Ts, points=600)
                band[i, j] = loop.nyquist if b is None else b
    fig, ax = plt.subplots(figsize=(7, 5))
    mesh = ax.pcolormesh(G, R, np.log10(band), cmap="viridis", shading="auto")
    bar = fig.colorbar(mesh, ax=ax)
    bar.set_label("log10 bandwidth of F [Hz]")
    g_stable = G[G > 1]
    lower = [r_complex_bounds(float(g))[0] for g in g_stable]
    upper = [r_complex_bounds(float(g))[1] for g in g_stable]
    bound = [stability_bound(float(g)) for g in g_stable]
    ax.plot(g_stable, upper, color="white", lw=1.2)
    ax.fill_between(
        g_stable,
        np.maximum(lower, bound),
        upper,
        facecolor="none",
        edgecolor="white",
        hatch="///",
        lw=0,
        label="complex poles (R− < R < R+)",
    )
    ax.plot(g_stable, bound, color="tab:red", lw=1.2, label="R = 1/(2(G+1)): unstable below")
    ax.axvline(1.0, color="tab:red", lw=1.2, ls="--", label="G = 1: unstable left")
    named: dict[tuple[float, float], list[str]] = {}
    for g, r, label in marks:
        named.setdefault((g, r), []).append(label)
    for (g, r), labels in named.items():
        ax.plot([g], [r], "o", color="tab:orange", ms=6, mec="k")
        ax.annotate(
            "\n".join(labels),
            (g, r),
            fontsize=7,
            xytext=(5, 3),
            textcoords="offset points",
            color="white",
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("G = δ1 / Ts")
    ax.set_ylabel("R = K / K_amb")
    ax.set_title(
        "stability and bandwidth of the force loop (4.27, 4.29); grey: unstable", fontsize=10
    )
    ax.set_facecolor("0.8")
    ax.legend(fontsize=7, loc="upper right")
    save_figure(fig, path)


def bode_s(path: Path, G: float, R: float, K_amb: float, Ts: float) -> None:
    """Bode plot of S (4.30): surface displacement [m] to force [N] (Fig. 4.6)."""
    plt = pyplot()
    nyquist = np.pi / Ts
    omega = np.geomspace(1e-3 * nyquist, nyquist, 800)
    response = frequency_response(*s_polynomials(G, R, K_amb), omega, Ts)
    fig, (mag, phase) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    mag.semilogx(omega, 20 * np.log10(np.abs(response)), color="tab:blue")
    mag.set_ylabel("|S| [dB re 1 N/m]")
    phase.semilogx(omega, np.degrees(np.unwrap(np.angle(response))), color="tab:blue")
    phase.set_ylabel("phase [°]")
    phase.set_xlabel("ω [rad/s] (Nyquist at the right edge)")
    mag.set_title(f"S(z) (4.30), K_amb = {K_amb:g} N/m, G = {G:g}, R = {R:g}", fontsize=10)
    for ax in (mag, phase):
        ax.grid(alpha=0.3, which="both")
    save_figure(fig, path)


def responses(path: Path, loops: list[tuple[str, LoopAnalysis]], rate: float) -> None:
    """Per loop: the force's response to a 1 N step of the reference (F), to a 1 mm step of
    the surface, and to the surface moving at ``rate`` [m/s] (S)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for name, loop in loops:
        if not loop.stable:
            continue
        slowest = loop.spectral_radius
        n = int(min(5000, max(60, 6 / max(1e-6, 1 - slowest))))
        t = np.arange(n) * loop.Ts
        axes[0].plot(t, loop.step_response(n), label=name, lw=1)
        axes[1].plot(t, loop.disturbance_response(np.full(n, 0.001)), lw=1)
        axes[2].plot(t, loop.disturbance_response(np.asarray(rate * t, dtype=float)), lw=1)
        axes[2].axhline(loop.ramp_error(rate), color="0.5", lw=0.6, ls="--")
    axes[0].set_title("1 N step of f_ref (F, 4.29)", fontsize=9)
    axes[1].set_title("1 mm step of the surface (S, 4.30)", fontsize=9)
    axes[2].set_title(f"surface at {1000 * rate:g} mm/s (S); dashed: K(δ1+Ts)v", fontsize=9)
    for ax in axes:
        ax.set_ylabel("f [N]")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    if loops:
        axes[0].legend(fontsize=7)
    save_figure(fig, path)
