"""Friction identification from logged unloaded motions (6.12–6.13, 6.16).

For every joint ``i``, with ``τ_model`` from the rigid-body model (6.1) at the logged
``q, q̇, q̈``, the friction parameters solve the least-squares problem (6.12)::

    φ(q̇_i) θ_i ≈ τ_i,mis − τ_i,model          θ_i = (d_p, tc_p, d_n, tc_n)

The fit's error relative to the joint's maximum torque (6.13) gives ``2σ_i``, and the
weighted deadzone (6.16) follows from them. A joint needs enough samples beyond the band
on both sides (``min_samples``): with too few, its parameters are not identified and the
function says which joint and how many samples it found.

``q̈`` is rarely logged: ``differentiate`` takes it from ``q̇`` by central differences on
the logged time stamps (``numpy.gradient``, second order, also on uneven stamps). The
stencil is symmetric, so the estimate has no lag (zero phase); it does amplify noise,
which enters (6.12) only through ``B q̈``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.errors import ForcectlError
from forcectl.estimation.conditioning import weighted_deadzone
from forcectl.estimation.friction import BAND, FrictionModel, regressor
from forcectl.model.dynamics import RobotDynamics
from forcectl.types import Matrix, Vector

MIN_SAMPLES = 50
"""Samples needed beyond the band, on each side, to identify a joint."""


class IdentificationError(ForcectlError):
    """The data cannot identify what was asked (too few samples, bad time stamps)."""


@dataclass(frozen=True)
class FrictionFit:
    """What ``identify_friction`` found."""

    model: FrictionModel
    two_sigma: Vector
    """Per joint, 2σ of the relative error (6.13) [fraction of τ_max]."""
    deadzone: float
    """The weighted deadzone (6.16) [fraction]."""
    error: Matrix
    """ε_i,rel (6.13) per sample and joint [fraction of τ_max]."""
    tau_model: Matrix
    """τ_model + fr of the fit per sample: the reconstructed torque [N·m]."""
    samples: dict[str, tuple[int, int, int]]
    """Per joint: samples with q̇ > band, q̇ < −band, and inside the band."""
    std_error: Matrix
    """Standard error of each parameter, from the fit's residual variance: a parameter
    whose ``std_error`` is not small against its value is not excited by the motions."""


def differentiate(t: Vector, x: Matrix) -> Matrix:
    """d x / dt by central differences (zero phase); ``t`` must increase strictly."""
    t = np.asarray(t, dtype=float)
    steps = np.diff(t)
    if t.size < 3:
        raise IdentificationError(f"need at least 3 samples to differentiate, got {t.size}")
    if not (steps > 0).all():
        k = int(np.argmax(steps <= 0))
        raise IdentificationError(
            f"time stamps must increase strictly; sample {k + 1} (t = {t[k + 1]:.6f} s) "
            f"follows t = {t[k]:.6f} s"
        )
    return np.gradient(np.asarray(x, dtype=float), t, axis=0, edge_order=2)


def identify_friction(
    dynamics: RobotDynamics,
    q: Matrix,
    qd: Matrix,
    qdd: Matrix,
    tau: Matrix,
    band: float = BAND,
    min_samples: int = MIN_SAMPLES,
) -> FrictionFit:
    """Least-squares friction (6.12) per joint from samples (rows) in the robot's order."""
    q, qd, qdd, tau = (np.asarray(a, dtype=float) for a in (q, qd, qdd, tau))
    names = dynamics.robot.names
    n = len(names)
    if not (q.shape == qd.shape == qdd.shape == tau.shape and q.ndim == 2 and q.shape[1] == n):
        raise IdentificationError(
            f"q, q̇, q̈ and τ must be samples × {n} joints; got shapes "
            f"{q.shape}, {qd.shape}, {qdd.shape}, {tau.shape}"
        )
    samples = {
        name: (
            int(np.count_nonzero(qd[:, i] > band)),
            int(np.count_nonzero(qd[:, i] < -band)),
            int(np.count_nonzero(np.abs(qd[:, i]) <= band)),
        )
        for i, name in enumerate(names)
    }
    short = [
        f"{name} ({p} above +{band:g}, {m} below −{band:g} rad/s)"
        for name, (p, m, _) in samples.items()
        if min(p, m) < min_samples
    ]
    if short:
        raise IdentificationError(
            f"too few samples beyond the ±{band:g} rad/s band (at least {min_samples} each "
            f"side) for: {', '.join(short)}"
        )
    tau_rb = np.array([dynamics.inverse_dynamics(*s) for s in zip(q, qd, qdd, strict=True)])
    y = tau - tau_rb  # τ_mis − τ_model of (6.12)
    theta = np.zeros((n, 4))
    std_error = np.zeros((n, 4))
    fitted = np.zeros_like(y)
    for i in range(n):
        phi = regressor(qd[:, i], band)
        theta[i] = np.linalg.lstsq(phi, y[:, i], rcond=None)[0]
        fitted[:, i] = phi @ theta[i]
        dof = max(phi.shape[0] - 4, 1)
        variance = float((y[:, i] - fitted[:, i]) @ (y[:, i] - fitted[:, i])) / dof
        std_error[i] = np.sqrt(variance * np.diag(np.linalg.pinv(phi.T @ phi)))
    error = (y - fitted) / dynamics.effort_max  # (6.13)
    two_sigma = 2.0 * error.std(axis=0, ddof=1)
    model = FrictionModel(tuple(names), theta, band, two_sigma)
    return FrictionFit(
        model, two_sigma, weighted_deadzone(two_sigma), error, tau_rb + fitted, samples, std_error
    )
