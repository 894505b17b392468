"""F (4.29), S (4.30), the bandwidth and the tuning of ``forcectl.stability.force_loop``.

Every expected value comes from outside the module under test: the polynomials the thesis
prints (seed, chapter 4, §4.1.3, typed in again here), a derivation by hand in the test's
docstring, or a step-by-step simulation of the loop from the thesis' equations. The
simulation here moves a tool position ε rather than the force (``simulated_contact``), so
that a displacement of the surface can enter the contact; its poles are those of
``tests/stability/test_poles.py``'s force-state simulation (4.24)+(4.25).

Conventions found by the simulation (``test_surface_step_is_rejected_and_ramp_leaves_...``):
the contact is f = K_amb (ε + d), ε the tool's position along the surface normal (into the
surface) and d the displacement of the surface towards the tool, the sign of the simulator's
surface height (``ElasticContact``: x_rel + Δ). ``disturbance_response(d)`` is the force that
d causes with that sign, f − f_ref = S(z) d; in (4.21)'s notation f = K (ε − ε_z0), d = −ε_z0:
(4.30) takes ε_z0 as an additive output disturbance and drops that sign. A surface advancing
at v (d = v t) leaves f − f_ref = +K (δ1 + Ts) v > 0, which ``ramp_error(v)`` returns.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from forcectl.stability.force_loop import (
    LoopAnalysis,
    bandwidth,
    r_complex_bounds,
    recommend,
    stability_bound,
    step_is_monotone,
)
from tests.stability.test_poles import simulated_poles

TS = 0.004
"""Cycle time [s], the thesis' (δ2 = Ts throughout, as in 4.26–4.30)."""
K_AMB = 1000.0
"""True contact stiffness [N/m], the value of Fig. 4.6."""


# -- independent pieces: the printed polynomials, a simulation, a brute-force recursion -------


def printed_phi_roots(G: float, R: float) -> np.ndarray:
    """Roots of Φ(z) = z² + z (2R − 2GR + 1)/(2GR) + (1 − 2R)/(2GR), as printed in (4.27)."""
    return np.roots([1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)])


def printed_f(G: float, R: float, z: complex | np.ndarray) -> complex | np.ndarray:
    """F(z) = (z + 1) / (2GR z² + (2R − 2GR + 1) z + (1 − 2R)), as printed in (4.29)."""
    return (z + 1) / (2 * G * R * z**2 + (2 * R - 2 * G * R + 1) * z + (1 - 2 * R))


def printed_gain(G: float, R: float, omega: float | np.ndarray) -> float | np.ndarray:
    """|F(e^{jωTs})| from the printed (4.29)."""
    return np.abs(printed_f(G, R, np.exp(1j * np.asarray(omega) * TS)))


def simulated_contact(
    G: float, R: float, d: np.ndarray, f_ref: np.ndarray, K_amb: float = K_AMB
) -> np.ndarray:
    """The force f[k] of a tool pressing on a surface that moves by d[k] [m], from rest.

    Per cycle: the contact f = K_amb (ε + d[k]) (4.21, with d = −ε_z0), the control law
    (4.25) ε̈ = (f_ref − f − (δ1 + δ2) K ε̇) / (K δ1 δ2) with the estimated K = R K_amb,
    δ1 = G Ts, δ2 = Ts, then ε̈ held for the cycle and integrated exactly (a double
    integrator: ε += Ts ε̇ + Ts²/2 ε̈, ε̇ += Ts ε̈), as the plant integrates q̈.
    """
    delta1, delta2, K = G * TS, TS, R * K_amb
    eps, eps_dot = 0.0, 0.0
    force = np.zeros(len(d))
    for k in range(len(d)):
        f = K_amb * (eps + d[k])
        force[k] = f
        eps_ddot = (f_ref[k] - f - (delta1 + delta2) * K * eps_dot) / (K * delta1 * delta2)
        eps, eps_dot = eps + TS * eps_dot + TS**2 / 2 * eps_ddot, eps_dot + TS * eps_ddot
    return force


def brute_step(G: np.ndarray, R: np.ndarray, n: int) -> np.ndarray:
    """F's unit-step response from rest by the difference equation of the printed (4.29),

        2GR y[k] = u[k−1] + u[k−2] − (2R − 2GR + 1) y[k−1] − (1 − 2R) y[k−2],  u[k≥0] = 1,

    for arrays of (G, R) at once; shape (n, len(G)). Diverging loops overflow to inf/nan."""
    G, R = np.asarray(G, dtype=float), np.asarray(R, dtype=float)
    a2, a1, a0 = 2 * G * R, 2 * R - 2 * G * R + 1, 1 - 2 * R
    y = np.zeros((n, G.size))
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(1, n):
            u = 1.0 + (1.0 if k >= 2 else 0.0)  # u[k−1] + u[k−2]
            previous = y[k - 2] if k >= 2 else 0.0
            y[k] = (u - a1 * y[k - 1] - a0 * previous) / a2
    return y


def brute_monotone(y: np.ndarray) -> np.ndarray:
    """Per column: +1 rises to 1 without falling back, −1 falls back (or diverges, or does not
    settle at 1), 0 undecided (a fall back between 1e-12 and 1e-7: the code's 1e-9 lies
    inside, so either answer is right)."""
    with np.errstate(over="ignore", invalid="ignore"):
        drop = -np.min(np.diff(y, axis=0), axis=0)
        settled = np.abs(y[-1] - 1.0) < 1e-6
    bad = ~np.isfinite(drop) | ~settled | (drop > 1e-7)
    good = np.isfinite(drop) & settled & (drop <= 1e-12)
    return np.where(bad, -1, np.where(good, 1, 0))


def independent_well_behaved(G: float, R: float, n: int = 6000) -> bool:
    """Stable and real by the printed (4.27) and rising without a fall back by the recursion;
    the undecided case counts as well behaved (a fall back under 1e-7 of the step)."""
    roots = printed_phi_roots(G, R)
    if np.max(np.abs(roots)) >= 1.0 - 1e-9 or np.any(np.abs(roots.imag) > 1e-12):
        return False
    return bool(brute_monotone(brute_step(np.array([G]), np.array([R]), n))[0] >= 0)


def exact_bandwidth(G: float, R: float) -> float:
    """The first ω where the printed |F| falls to 1/√2, by a dense scan then brentq [Hz]."""
    nyquist = math.pi / TS
    omega = np.geomspace(1e-12 * nyquist, nyquist, 20000)
    below = np.nonzero(printed_gain(G, R, omega) < 1 / math.sqrt(2))[0]
    i = int(below[0])
    assert i > 0
    w = brentq(
        lambda x: printed_gain(G, R, x) - 1 / math.sqrt(2), omega[i - 1], omega[i], xtol=1e-14
    )
    return w / (2 * math.pi)


# -- acceptance of the issue -----------------------------------------------------------------


def test_r_equal_one_is_stable_exactly_for_g_above_one() -> None:
    """After (4.28): asymptotically stable "solo per δ1 > Ts (G > 1)"."""
    for G in (0.3, 0.9, 0.999, 1.0):
        assert not LoopAnalysis.of(G, 1.0).stable, G
    for G in (1.001, 1.01, 1.5, 7.5, 25.0, 1e3, 1e5):
        assert LoopAnalysis.of(G, 1.0).stable, G


def test_g_equal_one_gives_poles_minus_one_and_one_half() -> None:
    """After (4.28): "per G = 1 ... si ottengono le radici z1 = −1, z2 = 1/2" (R = 1); also the
    eigenvalues of the simulated one-cycle map of test_stability."""
    loop = LoopAnalysis.of(1.0, 1.0)
    np.testing.assert_allclose(np.sort(loop.poles.real), [-1.0, 0.5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(loop.poles.imag, 0.0, atol=1e-12)
    np.testing.assert_allclose(
        np.sort(simulated_poles(1.0, 1.0).real), [-1.0, 0.5], rtol=0, atol=1e-12
    )
    assert loop.real and not loop.stable


@pytest.mark.parametrize(
    ("G", "R"), [(1.5, 1.0), (7.5, 1.0), (25.0, 1.0), (25.0, 0.05), (25.0, 10.0), (300.0, 3.0)]
)
def test_f_has_unit_static_gain_and_is_the_simulated_reference_response(G: float, R: float):
    """(4.29) "guadagno statico unitario": F(1) = 2 / 2 = 1 by hand (Φ'(1) = 2GR + 2R − 2GR
    + 1 + 1 − 2R = 2). The step response is that of the simulated loop, sample by sample
    (f[0] = 0: F is strictly proper, the first cycle's ε̈ moves the force one cycle later),
    and settles at 1."""
    loop = LoopAnalysis.of(G, R, TS, K_AMB)
    assert loop.static_gain == pytest.approx(1.0, abs=1e-12)
    assert printed_f(G, R, 1.0) == pytest.approx(1.0, abs=1e-12)
    n = 400
    simulated = simulated_contact(G, R, np.zeros(n), np.ones(n))
    np.testing.assert_allclose(loop.step_response(n), simulated, rtol=0, atol=1e-9)
    assert simulated[0] == 0.0
    settle = int(np.ceil(np.log(1e-10) / np.log(loop.spectral_radius)))
    assert loop.step_response(settle)[-1] == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize(("G", "R"), [(7.5, 1.0), (25.0, 1.0), (25.0, 0.5), (3.0, 2.0)])
def test_surface_step_is_rejected_and_ramp_leaves_a_constant_error(G: float, R: float):
    """(4.30): the zero at z = 1 rejects a step of the surface; a ramp leaves a constant error.

    The surface steps by 2 mm at cycle 10, then from cycle 1500 advances at v = 1 mm/s
    (d[k] = 2 mm + v Ts (k − 1500)). By hand, the final value of S(z) v Ts z/(z − 1)² is
    K_amb 2R (G + 1) v Ts / Φ'(1) = K_amb R (G + 1) Ts v = K (δ1 + Ts) v. The simulated
    force, with f_ref = 0 so that f is the error, goes back to 0 after the step and to
    +K (δ1 + Ts) v on the ramp (d > 0 pushes the surface into the tool: more force), and
    ``disturbance_response`` is that simulated force sample by sample: same sign, no
    offset of a cycle (both feed d[k] through to f[k] in the same cycle).
    """
    v, n, ramp_start = 0.001, 4000, 1500
    k = np.arange(n)
    d = np.where(k >= 10, 0.002, 0.0) + np.where(k >= ramp_start, v * TS * (k - ramp_start), 0.0)
    loop = LoopAnalysis.of(G, R, TS, K_AMB)
    simulated = simulated_contact(G, R, d, np.zeros(n))
    predicted = loop.disturbance_response(d)
    np.testing.assert_allclose(predicted, simulated, rtol=0, atol=1e-9)

    assert simulated[10] == pytest.approx(K_AMB * 0.002)  # the step reaches f at once
    assert abs(simulated[ramp_start - 1]) < 1e-9  # ... and is rejected
    expected = R * K_AMB * (G * TS + TS) * v  # K (δ1 + Ts) v
    assert expected > 0
    assert simulated[-1] == pytest.approx(expected, rel=1e-9)
    assert loop.ramp_error(v) == pytest.approx(expected, rel=1e-12)
    assert predicted[-1] == pytest.approx(loop.ramp_error(v), rel=1e-9)
    # the error depends on the estimate K and on δ1, not on the true stiffness
    stiffer = simulated_contact(G, R / 2, d, np.zeros(n), K_amb=2 * K_AMB)
    assert stiffer[-1] == pytest.approx(expected, rel=1e-9)


# -- bandwidth ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("G", "R"),
    [(1.5, 1.0), (7.5, 1.0), (25.0, 1.0), (25.0, 0.05), (25.0, 10.0), (1.05, 0.3), (100, 0.02)],
)
def test_bandwidth_is_where_the_printed_f_is_minus_3_db(G: float, R: float) -> None:
    """|F(e^{jωTs})| from the printed (4.29) at the returned frequency is 1/√2, and the
    frequency is the first crossing (found here by a dense scan and brentq) to 1e-5: the
    code interpolates linearly in log ω between samples ~2.3e-3 apart in log ω, an error of
    order (2.3e-3)²/8 ≈ 7e-7 relative for a smooth |F|; (25, 0.05) has complex poles."""
    b = bandwidth(G, R, TS)
    assert b is not None
    assert printed_gain(G, R, 2 * math.pi * b) == pytest.approx(1 / math.sqrt(2), abs=1e-3)
    assert b == pytest.approx(exact_bandwidth(G, R), rel=1e-5)
    assert LoopAnalysis.of(G, R, TS).bandwidth == b


@pytest.mark.parametrize("G", [200.0, 1000.0, 1e4])
def test_bandwidth_of_a_slow_loop_is_the_first_order_one(G: float) -> None:
    """For large G at R = 1 the loop is a first-order lag with time constant δ1, whose
    bandwidth is 1/(2π δ1).

    By hand (a = 1/G): the roots of (4.28) have sum 1 − 3a/2 and product −a/2, so
    z2 = 1 − a + a²/2 + a³/4 + …, z1 = −a/2 − a²/2 + …; z2 = e^{−b} with b = a (1 − 5a²/12),
    the pole of a lag of time constant δ1 sampled every Ts, up to O(a²). With F(1) = 1,
    F(z) = [(z + 1)/2] [(1 − z1)/(z − z1)] [(1 − z2)/(z − z2)]: at ωTs ≈ a the first factor
    is cos(ωTs/2) = 1 − a²/8, the second 1 + O(a³). The lag alone crosses 1/√2 where
    sin(ωTs/2) = sinh(b/2), ωTs = b (1 + b²/12), and the cos factor moves the crossing by
    −a³/4: ωTs = a (1 − 7a²/12). So bandwidth = (1 − 7/(12G²)) / (2π δ1): within 1/G² of the
    first-order value, plus the interpolation allowance of 1e-5 (previous test). G = 1e4
    (δ1 = 40 s) crosses below 10⁻⁴ of Nyquist, where the code's first grid starts.
    """
    delta1 = G * TS
    b = LoopAnalysis.of(G, 1.0, TS).bandwidth
    assert b is not None
    assert b * 2 * math.pi * delta1 == pytest.approx(1.0, rel=1 / G**2 + 1e-5)
    assert exact_bandwidth(G, 1.0) * 2 * math.pi * delta1 == pytest.approx(
        1 - 7 / (12 * G**2), abs=1 / G**3
    )


def test_bandwidth_grows_as_g_and_r_fall() -> None:
    """After (4.29): "la banda passante ... cresca al diminuire di G e di R" (real poles)."""
    over_g = [bandwidth(G, 1.0, TS) for G in (2.0, 5.0, 25.0, 100.0)]
    over_r = [bandwidth(25.0, R, TS) for R in (0.2, 1.0, 5.0, 25.0)]
    for values in (over_g, over_r):
        assert all(b is not None for b in values)
        assert values == sorted(values, reverse=True)


# -- where the poles are complex, where the loop is stable -------------------------------------


@pytest.mark.parametrize("G", [1.05, 1.5, 2.0, 3.0, 7.5, 25.0, 100.0, 1000.0])
def test_r_complex_bounds_bracket_the_complex_poles(G: float) -> None:
    """By numpy's roots of the printed (4.27): complex just inside (R−, R+) and at its
    geometric middle, real just outside (0.1 % away from each end)."""
    lo, hi = r_complex_bounds(G)
    assert 0 < lo < hi
    for R in (lo * 1.001, math.sqrt(lo * hi), hi * 0.999):
        assert np.all(np.abs(printed_phi_roots(G, R).imag) > 0), R
    for R in (lo * 0.999, hi * 1.001, 10 * hi):
        assert np.all(printed_phi_roots(G, R).imag == 0), R


@pytest.mark.parametrize("G", [1.05, 1.5, 2.0, 7.5, 25.0, 100.0, 1000.0])
def test_stability_bound_separates_stable_from_unstable(G: float) -> None:
    """Printed (4.27): all roots inside the unit circle 0.1 % above the bound, one outside
    0.1 % below; the bound lies between R− and R+ (the poles are complex there, so the
    loop loses stability as a complex pair, Fig. 4.3)."""
    bound = stability_bound(G)
    assert np.max(np.abs(printed_phi_roots(G, bound * 1.001))) < 1.0
    assert np.max(np.abs(printed_phi_roots(G, bound * 0.999))) > 1.0
    lo, hi = r_complex_bounds(G)
    assert lo < bound < hi
    assert LoopAnalysis.of(G, bound * 1.001).stable
    assert not LoopAnalysis.of(G, bound * 0.999).stable


# -- monotone step response ------------------------------------------------------------------


def test_step_is_monotone_agrees_with_the_recursion_of_4_29() -> None:
    """On a 19 × 18 grid of (G, R), G from 0.5 to 60 and R from 0.02 to 8 (unstable, complex
    and real poles; time constants up to ~500 cycles, so 20000 cycles settle), against the
    step response of the printed difference equation. Undecided points (a fall back between
    1e-12 and 1e-7) are skipped; a few at most, on the boundary."""
    Gs = np.concatenate([[0.5], np.geomspace(1.02, 60.0, 18)])
    Rs = np.geomspace(0.02, 8.0, 18)
    G, R = (a.ravel() for a in np.meshgrid(Gs, Rs))
    truth = brute_monotone(brute_step(G, R, 20000))
    decided = truth != 0
    assert np.count_nonzero(~decided) <= 5
    assert np.count_nonzero(truth == 1) > 50 and np.count_nonzero(truth == -1) > 50
    code = np.array([step_is_monotone(float(g), float(r)) for g, r in zip(G, R, strict=True)])
    wrong = [
        (float(g), float(r), int(t))
        for g, r, t, c in zip(G[decided], R[decided], truth[decided], code[decided], strict=True)
        if (t == 1) != c
    ]
    assert wrong == []


@pytest.mark.parametrize("R", [1.0, 2.0, 8.0])
def test_g_equal_one_is_not_monotone_though_f_alone_rises(R: float) -> None:
    """At G = 1 the pole −1 of (4.27) cancels the zero z = −1 of (4.29): F's response from
    rest is the first-order 1 − p^k (here the recursion rises to 1), while the loop is at
    the stability limit (ε̇ alternates, test_force). ``step_is_monotone`` counts an
    unstable loop as not monotone: by its definition, not by F's response."""
    y = brute_step(np.array([1.0]), np.array([R]), 2000)
    assert brute_monotone(y)[0] == 1
    assert not step_is_monotone(1.0, R)


# -- recommend -------------------------------------------------------------------------------

GRID = np.geomspace(1.05, 2000.0, 120)
"""δ1/Ts candidates, ``recommend``'s documented default (report.md: 120 values, 1.05–2000 Ts)."""


def stiffnesses(K_amb_range: tuple[float, float]) -> np.ndarray:
    """50 contact stiffnesses over the range, ends included (the code checks 9)."""
    return np.geomspace(K_amb_range[0], K_amb_range[1], 50)


def worst_bandwidth(G: float, K: float, K_amb_range: tuple[float, float]) -> float:
    """The lowest exact bandwidth [Hz] over the 50 stiffnesses."""
    return min(exact_bandwidth(G, K / k) for k in stiffnesses(K_amb_range))


@pytest.mark.parametrize(
    ("K", "K_amb_range"),
    [
        (1000.0, (500.0, 2000.0)),
        (1000.0, (800.0, 1200.0)),
        (1000.0, (200.0, 5000.0)),
        (3000.0, (500.0, 2000.0)),
        (300.0, (500.0, 2000.0)),
    ],
)
def test_recommended_delta1_is_the_smallest_that_stays_well_behaved(
    K: float, K_amb_range: tuple[float, float]
) -> None:
    """With K given: the δ1 returned is well behaved (independently: printed roots and the
    recursion) at 50 stiffnesses over the range, and the grid value just below is not at
    some of them.

    By hand, for the grid: with real poles p1 > p2, h[k] ∝ (p1 + 1) p1^(k−1) − (p2 + 1)
    p2^(k−1), which stays ≥ 0 exactly when p1 + p2 ≥ 0 (both poles ≥ 0, or the positive
    one dominating), i.e. R (G − 1) ≥ 1/2 by (4.27)'s sum of roots. With R ≥ R+(G) for
    real poles, the well-behaved R form [max(R+, 1/(2(G − 1))), ∞): the stiffest contact
    (smallest R) decides, which the last assertion checks.
    """
    tuning = recommend(TS, K_amb_range, K=K, G_grid=GRID)
    assert tuning is not None
    assert tuning.K == K
    G = tuning.delta1 / TS
    i = int(np.argmin(np.abs(GRID - G)))
    assert GRID[i] == pytest.approx(G, rel=1e-12)
    assert all(independent_well_behaved(G, K / k) for k in stiffnesses(K_amb_range))
    if i > 0:
        below = float(GRID[i - 1])
        assert not all(independent_well_behaved(below, K / k) for k in stiffnesses(K_amb_range))

    def boundary(g: float) -> float:
        r_plus = ((3 * g - 1) + 2 * math.sqrt(2 * g * (g - 1))) / (2 * (1 + g) ** 2)
        return max(r_plus, 1 / (2 * (g - 1)))

    first = next(float(g) for g in GRID if K / K_amb_range[1] >= boundary(float(g)))
    assert first == pytest.approx(G, rel=1e-12)


@pytest.mark.parametrize("K_amb_range", [(500.0, 2000.0), (800.0, 1200.0), (250.0, 4000.0)])
def test_recommended_pair_is_well_behaved_and_beats_the_thesis_choice(
    K_amb_range: tuple[float, float],
) -> None:
    """With K free: the pair is well behaved at 50 stiffnesses, and its worst bandwidth over
    them (exact, from the printed F) is at least that of the thesis' δ1 = 0.03 s, K = K_amb
    = 1000 N/m (wipe_circle.yaml). For 250–4000 N/m the thesis pair is not even well behaved
    (R = 0.25 < R+(7.5) ≈ 0.286 at the stiffest contact: complex poles); the worst case is
    the softest contact for both (bandwidth falls as R grows)."""
    tuning = recommend(TS, K_amb_range, G_grid=GRID)
    assert tuning is not None
    G = tuning.delta1 / TS
    assert all(independent_well_behaved(G, tuning.K / k) for k in stiffnesses(K_amb_range))
    thesis = worst_bandwidth(7.5, 1000.0, K_amb_range)
    assert worst_bandwidth(G, tuning.K, K_amb_range) >= thesis
    # the reported bandwidths are those of the ends of the range
    stiff, soft = tuning.bandwidth_range
    assert stiff == pytest.approx(exact_bandwidth(G, tuning.K / K_amb_range[1]), rel=1e-5)
    assert soft == pytest.approx(exact_bandwidth(G, tuning.K / K_amb_range[0]), rel=1e-5)
