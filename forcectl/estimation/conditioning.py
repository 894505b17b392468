"""From residuals to a contact force (6.9–6.10) and the deadzones that clean it (6.14–6.16).

* ``external_wrench``: ``f = pinv(Jᵀ) r`` (6.10), the least-squares wrench of a redundant
  arm. Near a singularity the pseudo-inverse would amplify noise without bound, so it is
  damped: singular values ``σ`` of ``J`` below ``sigma_min`` get ``σ / (σ² + λ²)`` with
  ``λ² = sigma_min² − σ²``, i.e. ``σ / sigma_min²``: continuous with ``1/σ`` at
  ``sigma_min``, never above ``1 / sigma_min``, and going to 0 with ``σ`` (a direction the
  arm cannot push in gets no force).
* ``weighted_norm`` (6.15): ``‖r‖_w = sqrt(Σ (r_i / τ_i,max)² / n)``, at most 1.
* ``weighted_deadzone`` (6.16): ``sqrt(Σ (2σ_i)² / n)`` from the identified 2σ of (6.13).
* ``apply_weighted_deadzone``: the deadzone on ``‖r‖_w``, keeping the direction of ``r``
  (the default: a per-component deadzone (6.14) rotates ``r`` and the force with it).
* ``apply_component_deadzones`` (6.14): ``deadzone(r_i, 2σ_i τ_i,max)`` per joint.
"""

from __future__ import annotations

import numpy as np

from forcectl import _kernels
from forcectl.types import Matrix, Vector

SIGMA_MIN = 1e-2
"""Singular values of J below this are damped in ``external_wrench``."""


def external_wrench(J: Matrix, r: Vector, sigma_min: float = SIGMA_MIN) -> Vector:
    """The wrench ``f`` with ``Jᵀ f ≈ r`` in least squares (6.10), damped near singularities.

    Jᵀ = V S Uᵀ, so its damped pseudo-inverse is U S⁺ Vᵀ; compiled
    (``cpp/kernels/estimation.hpp``) from the eigen-decomposition of J Jᵀ, which gives the
    same U and S² (numpy's SVD of a 6 × 7 matrix and the products around it are mostly
    overhead)."""
    f = np.empty(J.shape[0])
    _kernels.external_wrench(J, np.asarray(r, dtype=float), sigma_min, f)
    return f


def weighted_norm(r: Vector, tau_max: Vector) -> float:
    """‖r‖_w of (6.15) [fraction of the joints' maximum torques]."""
    scaled = np.asarray(r, dtype=float) / np.asarray(tau_max, dtype=float)
    return float(np.sqrt(np.mean(scaled**2)))


def weighted_deadzone(two_sigma: Vector) -> float:
    """The deadzone on ``‖r‖_w`` (6.16) from the per-joint 2σ of (6.13) (fractions)."""
    return float(np.sqrt(np.mean(np.asarray(two_sigma, dtype=float) ** 2)))


def apply_weighted_deadzone(r: Vector, tau_max: Vector, deadzone: float) -> Vector:
    """Shrink ``‖r‖_w`` by ``deadzone`` (to 0 inside it), keeping the direction of ``r``."""
    r = np.asarray(r, dtype=float)
    norm = weighted_norm(r, tau_max)
    if norm <= deadzone:
        return np.zeros_like(r)
    return r * ((norm - deadzone) / norm)


def apply_component_deadzones(r: Vector, tau_max: Vector, two_sigma: Vector) -> Vector:
    """``deadzone(r_i, 2σ_i τ_i,max)`` per component (6.14); rotates ``r`` in general."""
    r = np.asarray(r, dtype=float)
    width = np.asarray(two_sigma, dtype=float) * np.asarray(tau_max, dtype=float)
    return np.sign(r) * np.maximum(np.abs(r) - width, 0.0)
