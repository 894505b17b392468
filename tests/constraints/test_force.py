"""Force reference and bounds (4.14–4.19) and the closed force loop (4.24–4.28)."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.constraints.base import ContextError, CycleContext
from forcectl.constraints.force import ForceBounds, ForceReference
from forcectl.model.frames import NormalKinematics
from tests.constraints.ctxhelp import TS, random_context

D1, D2, K = 0.3, 0.004, 800.0


def thesis_row(ctx: CycleContext, f_target: float, d1: float, d2: float, k: float):
    """(4.18)–(4.19) typed in from the thesis.

    A = δ2 δ1 K J_Δ,  b = f* − f_mis − K (δ2 J_Δ + δ2 δ1 J̇_Δ + δ1 J_Δ) q̇.
    """
    assert ctx.normal is not None
    J, Jdot_qd = ctx.normal.J, ctx.normal.bias
    A = d2 * d1 * k * J
    b = f_target - ctx.force - k * (d2 * (J @ ctx.qd) + d2 * d1 * Jdot_qd + d1 * (J @ ctx.qd))
    return A, b


def filtered_force(ctx: CycleContext, qdd: np.ndarray, d1: float, d2: float, k: float) -> float:
    """δ2 δ1 f̈ + (δ1 + δ2) ḟ + f with ḟ = K J_Δ q̇ (4.8) and f̈ = K (J_Δ q̈ + J̇_Δ q̇) (4.15)."""
    assert ctx.normal is not None
    f_dot = k * ctx.normal.J @ ctx.qd
    f_ddot = k * (ctx.normal.J @ qdd + ctx.normal.bias)
    return float(d2 * d1 * f_ddot + (d1 + d2) * f_dot + ctx.force)


@pytest.mark.parametrize("n_paths", [0, 1])
def test_reference_row_is_4_18_4_19(n_paths: int) -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        ctx = random_context(rng, n_paths=n_paths)
        rows = ForceReference(3.0, D1, D2, K).rows(ctx)
        A, b = thesis_row(ctx, 3.0, D1, D2, K)
        assert rows.A.shape == (1, ctx.n_u)
        np.testing.assert_allclose(rows.A[0, : ctx.n_joints], A, rtol=1e-13)
        np.testing.assert_array_equal(rows.A[0, ctx.n_joints :], 0.0)
        np.testing.assert_allclose(rows.lower, [b], rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(rows.lower, rows.upper)


def test_reference_row_imposes_the_second_order_force_dynamics() -> None:
    """Any q̈ solving the row gives δ2 δ1 f̈ + (δ1 + δ2) ḟ + f = f_ref (4.14)."""
    rng = np.random.default_rng(2)
    for _ in range(20):
        ctx = random_context(rng, n_paths=0)
        d1, d2, k = rng.uniform(0.01, 3.0), rng.uniform(0.001, 0.01), rng.uniform(10, 1e4)
        f_ref = rng.uniform(0.5, 6.0)
        rows = ForceReference(f_ref, d1, d2, k).rows(ctx)
        qdd = np.linalg.lstsq(rows.A, rows.lower, rcond=None)[0]
        qdd += (np.eye(ctx.n_joints) - np.linalg.pinv(rows.A) @ rows.A) @ rng.normal(size=7)
        assert filtered_force(ctx, qdd, d1, d2, k) == pytest.approx(f_ref, rel=1e-9)


def test_bounds_rows_use_the_two_targets() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        ctx = random_context(rng)
        rows = ForceBounds(1.0, 5.0, D1, D2, K).rows(ctx)
        A, b_lo = thesis_row(ctx, 1.0, D1, D2, K)
        _, b_hi = thesis_row(ctx, 5.0, D1, D2, K)
        np.testing.assert_allclose(rows.A[0, :7], A, rtol=1e-13)
        assert rows.A[0, 7] == 0.0
        assert rows.lower[0] == pytest.approx(b_lo, rel=1e-12, abs=1e-12)
        assert rows.upper[0] == pytest.approx(b_hi, rel=1e-12, abs=1e-12)
        assert rows.lower[0] < rows.upper[0]
        # every q̈ inside the band keeps the filtered force between the bounds
        for t in (0.0, 0.3, 1.0):
            y = (1 - t) * rows.lower[0] + t * rows.upper[0]
            qdd = rows.A[0, :7] * y / (rows.A[0, :7] @ rows.A[0, :7])
            f = filtered_force(ctx, qdd, D1, D2, K)
            assert 1.0 - 1e-9 <= f <= 5.0 + 1e-9


def test_equal_bounds_act_as_a_reference() -> None:
    ctx = random_context(np.random.default_rng(4))
    bounds = ForceBounds(3.0, 3.0, D1, D2, K).rows(ctx)
    ref = ForceReference(3.0, D1, D2, K).rows(ctx)
    np.testing.assert_array_equal(bounds.A, ref.A)
    np.testing.assert_array_equal(bounds.lower, ref.lower)
    np.testing.assert_array_equal(bounds.upper, ref.upper)


def test_needs_normal_kinematics() -> None:
    ctx = random_context(np.random.default_rng(5), normal=None)
    with pytest.raises(ContextError, match="force"):
        ForceReference(3.0, D1, D2, K).rows(ctx)
    with pytest.raises(ContextError, match="force_bounds"):
        ForceBounds(1.0, 5.0, D1, D2, K).rows(ctx)


def test_bounds_lower_above_upper_is_rejected() -> None:
    with pytest.raises(ValueError, match=r"ForceBounds.*5.*1") as err:
        ForceBounds(5.0, 1.0, D1, D2, K)
    assert "lower" in str(err.value) and "upper" in str(err.value)


@pytest.mark.parametrize(
    ("arg", "kwargs"),
    [
        ("delta1", {"delta1": 0.0}),
        ("delta2", {"delta2": -0.004}),
        ("stiffness", {"stiffness": 0.0}),
        ("delta1", {"delta1": float("nan")}),
    ],
)
@pytest.mark.parametrize("cls", [ForceReference, ForceBounds])
def test_parameters_must_be_positive(cls: type, arg: str, kwargs: dict[str, float]) -> None:
    params = {"delta1": D1, "delta2": D2, "stiffness": K, **kwargs}
    bad = kwargs[arg]
    with pytest.raises(ValueError) as err:
        if cls is ForceReference:
            cls(3.0, **params)
        else:
            cls(1.0, 5.0, **params)
    message = str(err.value)
    assert cls.__name__ in message and arg in message and repr(bad) in message


def simulate_force_loop(
    G: float,
    R: float,
    steps: int,
    K_amb: float = 1000.0,
    f_ref: float = 3.0,
    delta2: float = TS,
) -> tuple[np.ndarray, np.ndarray]:
    """1-D contact, J_Δ = 1: ε̈ from the force row, ε integrated by (4.34–4.35), f = K_amb ε.

    δ1 = G Ts, δ2 (Ts by default, as in 4.26), the row's stiffness K = R K_amb.
    Returns f_k − f_ref and ε̇_k.
    """
    k = R * K_amb
    row = ForceReference(f_ref, G * TS, delta2, k)
    eps, eps_dot = 0.0, 0.0
    errors, rates = [], []
    for _ in range(steps):
        f = K_amb * eps
        errors.append(f - f_ref)
        rates.append(eps_dot)
        ctx = CycleContext(
            Ts=TS,
            q=np.array([eps]),
            qd=np.array([eps_dot]),
            q_lower=np.array([-1.0]),
            q_upper=np.array([1.0]),
            qd_max=np.array([1.0]),
            qdd_max=np.array([1.0]),
            normal=NormalKinematics(depth=eps, J=np.array([1.0]), bias=0.0),
            force=f,
        )
        rows = row.rows(ctx)
        eps_ddot = rows.lower[0] / rows.A[0, 0]  # the row satisfied exactly
        eps += TS * eps_dot + 0.5 * TS**2 * eps_ddot
        eps_dot += TS * eps_ddot
    return np.array(errors), np.array(rates)


def char_poly_roots(G: float, R: float) -> np.ndarray:
    """(4.27) with R = K / K_amb; (4.28) when R = 1."""
    if R == 1.0:
        coeffs = [1.0, (3 - 2 * G) / (2 * G), -1 / (2 * G)]
    else:
        coeffs = [1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)]
    return np.roots(coeffs)


@pytest.mark.parametrize(
    ("G", "R"), [(5.0, 1.0), (25.0, 1.0), (75.0, 1.0), (25.0, 2.0), (25.0, 0.6)]
)
def test_closed_loop_converges_with_the_dominant_pole(G: float, R: float) -> None:
    roots = char_poly_roots(G, R)
    assert np.all(np.isreal(roots))
    dominant = float(np.real(roots[np.argmax(np.abs(roots))]))
    assert abs(dominant) < 1.0
    # long enough for the other pole to die out, short of round-off
    steps = int(np.ceil(np.log(1e-9) / np.log(dominant)))
    e, _ = simulate_force_loop(G, R, steps)
    ratios = e[-20:][1:] / e[-20:][:-1]
    np.testing.assert_allclose(ratios, dominant, rtol=1e-5)
    assert abs(e[-1]) < 1e-7 * abs(e[0])


def test_closed_loop_g_equal_one_is_marginal() -> None:
    """G = 1, R = 1: poles −1 and 1/2 (thesis, after 4.28), at the stability limit.

    The pole −1 cancels against the zero of F(z) (4.29), so the force error halves each
    cycle while the contact velocity ε̇ keeps alternating with a non-decaying amplitude.
    """
    np.testing.assert_allclose(sorted(char_poly_roots(1.0, 1.0)), [-1.0, 0.5], atol=1e-12)
    e, v = simulate_force_loop(1.0, 1.0, 120)
    np.testing.assert_allclose(e[1:16] / e[:15], 0.5, rtol=1e-9)  # before round-off
    tail = v[-40:]
    np.testing.assert_allclose(tail[1:] / tail[:-1], -1.0, rtol=1e-9)
    assert abs(tail[-1]) > 0.1


def test_closed_loop_g_below_one_diverges() -> None:
    e, _ = simulate_force_loop(0.8, 1.0, 200)
    assert abs(e[-1]) > 1e3 * abs(e[0])


@pytest.mark.parametrize(("delta1", "delta2"), [(0.03, 0.008), (0.3, 0.02), (0.05, 0.004)])
def test_closed_loop_decay_matches_the_poles_for_any_delta2(delta1: float, delta2: float) -> None:
    """``loop_poles`` (4.24–4.25 with δ2 kept) predicts the simulated error decay."""
    from forcectl.stability.poles import loop_poles

    radius = float(np.max(np.abs(loop_poles(TS, delta1, delta2, 1000.0, 1000.0))))
    errors, _ = simulate_force_loop(delta1 / TS, 1.0, 4000, delta2=delta2)
    e = np.abs(errors)
    window = np.nonzero((e < 1e-3) & (e > 1e-9))[0]  # away from the start and the FP floor
    assert window.size > 20
    ratios = e[window[1:]] / e[window[:-1]]
    measured = float(np.exp(np.mean(np.log(ratios[np.diff(window) == 1]))))
    assert radius < 1.0
    assert measured == pytest.approx(radius, rel=1e-3)
