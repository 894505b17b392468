"""Force-loop stability (4.20–4.30): poles of (4.27)/(4.28) and of the loop for any δ2."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.analysis.stability import force_loop_poles, is_asymptotically_stable, loop_poles
from forcectl.constraints import CycleContext, ForceReference
from forcectl.model.frames import NormalKinematics

TS = 0.004


def _thesis_427(G: float, R: float) -> np.ndarray:
    # Φ(z) = z² + z (2R − 2GR + 1)/(2GR) + (1 − 2R)/(2GR)   (4.27), typed from the thesis
    return np.roots([1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)])


@pytest.mark.parametrize(
    ("G", "R"), [(1.0, 1.0), (7.5, 1.0), (25.0, 0.1), (25.0, 10.0), (2.0, 0.3)]
)
def test_poles_match_4_27(G: float, R: float) -> None:
    expected = np.sort_complex(_thesis_427(G, R))
    np.testing.assert_allclose(np.sort_complex(force_loop_poles(G, R)), expected, atol=1e-12)
    general = loop_poles(TS, G * TS, TS, R * 1000.0, 1000.0)
    np.testing.assert_allclose(np.sort_complex(general), expected, atol=1e-9)


def test_g_equal_one_is_the_stability_limit_4_28() -> None:
    np.testing.assert_allclose(sorted(force_loop_poles(1.0, 1.0).real), [-1.0, 0.5], atol=1e-12)
    assert not is_asymptotically_stable(1.0, 1.0)
    assert is_asymptotically_stable(1.01, 1.0)
    assert not is_asymptotically_stable(0.9, 1.0)


def _simulate_error_ratio(delta1: float, delta2: float, K: float, K_amb: float) -> float:
    """Run the 1-D loop with the product's force row solved exactly; late error ratio."""
    row = ForceReference(3.0, delta1, delta2, K)
    eps, eps_d = 0.0, 0.0  # penetration and its rate; J_Δ = 1, J̇_Δ q̇ = 0
    errors = []
    for _ in range(4000):
        f = K_amb * eps
        ctx = CycleContext(
            Ts=TS,
            q=np.array([eps]),
            qd=np.array([eps_d]),
            q_lower=np.array([-1.0]),
            q_upper=np.array([1.0]),
            qd_max=np.array([1.0]),
            qdd_max=np.array([1.0]),
            normal=NormalKinematics(depth=eps, J=np.array([1.0]), bias=0.0),
            force=f,
        )
        rows = row.rows(ctx)
        acc = rows.lower[0] / rows.A[0, 0]
        eps += TS * eps_d + 0.5 * TS**2 * acc  # (4.34)
        eps_d += TS * acc  # (4.35)
        errors.append(abs(K_amb * eps - 3.0))
    e = np.array(errors)
    # the asymptotic decay, away from the start and from the floating-point floor
    window = np.nonzero((e < 1e-3) & (e > 1e-9))[0]
    assert window.size > 20
    ratios = e[window[1:]] / e[window[:-1]]
    return float(np.exp(np.mean(np.log(ratios[np.diff(window) == 1]))))


@pytest.mark.parametrize(("delta1", "delta2"), [(0.03, 0.008), (0.3, 0.02), (0.05, 0.004)])
def test_general_delta2_poles_predict_the_simulated_decay(delta1: float, delta2: float) -> None:
    K = K_amb = 1000.0
    radius = float(np.max(np.abs(loop_poles(TS, delta1, delta2, K, K_amb))))
    assert radius < 1.0
    assert _simulate_error_ratio(delta1, delta2, K, K_amb) == pytest.approx(radius, rel=1e-3)
