"""Force-loop stability (4.20–4.30) against what the thesis prints and an independent simulation.

The printed values are in the seed (``shared/seed/thesis-nicolis-2014.md``), chapter 4,
§4.1.3 "Analisi di stabilità e robustezza": the text after (4.28) and around Figures 4.2–4.6.
The seed is text extracted without page numbers, so equations and figures are cited instead.
The thesis prints only a few numbers (the poles −1 and 1/2 at G = 1, the limits 0 and 1 for
G → ∞, unit static gain, 60 dB at ω → ∞ in Fig. 4.6); its other statements are qualitative
(roots always real for R = 1, stable iff G > 1, complex poles before instability when K is
underestimated). Where a test needs a number the thesis does not print, it is derived by hand
from the printed polynomial (4.27) in the test's docstring, and (4.27) itself is checked against
a step-by-step simulation of the loop (4.24)+(4.25), which does not use the code's expressions.

That the poles also predict the loop simulated through the force row is checked in
tests/constraints/test_force.py.
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest

from forcectl.stability.poles import (
    closed_loop_matrix,
    force_loop_poles,
    is_asymptotically_stable,
    loop_poles,
    spectral_radius,
)

TS = 0.004
"""Cycle time [s] (any value: with δ2 = Ts the poles depend on G and R only)."""
K_AMB = 1000.0
"""True contact stiffness [N/m], the value of Fig. 4.6."""


def simulated_step(
    x: np.ndarray, Ts: float, delta1: float, delta2: float, K: float, K_amb: float
) -> np.ndarray:
    """One cycle of the loop, from the thesis' equations, with f_ref = 0; x = (f [N], ε̇ [m/s]).

    Control law (4.25) with the designer's stiffness K, then the double integrator (4.24) on
    the force with the true stiffness: ḟ = K_amb ε̇ (4.22), f̈ = K_amb ε̈ (4.23).
    """
    f, eps_dot = x
    eps_ddot = (0.0 - f - (delta1 + delta2) * K * eps_dot) / (K * delta1 * delta2)  # (4.25)
    f_dot, f_ddot = K_amb * eps_dot, K_amb * eps_ddot
    return np.array(
        [f + Ts * f_dot + Ts**2 / 2 * f_ddot, (f_dot + Ts * f_ddot) / K_amb]  # (4.24)
    )


def simulated_map(Ts: float, delta1: float, delta2: float, K: float, K_amb: float) -> np.ndarray:
    """The loop's one-step state map, read off by simulating one cycle from each unit state."""
    return np.column_stack([simulated_step(e, Ts, delta1, delta2, K, K_amb) for e in np.eye(2)])


def simulated_poles(G: float, R: float, delta2: float = TS) -> np.ndarray:
    return np.linalg.eigvals(simulated_map(TS, G * TS, delta2, R * K_AMB, K_AMB))


def assert_same_poles(actual: np.ndarray, expected: np.ndarray, atol: float) -> None:
    np.testing.assert_allclose(np.sort_complex(actual), np.sort_complex(expected), atol=atol)


# -- the printed values ---------------------------------------------------------------------


def test_g_equal_one_gives_poles_minus_one_and_one_half() -> None:
    """Text after (4.28): "per G = 1 si arriva al limite di stabilità e si ottengono le radici
    z1 = −1, z2 = 1/2" (R = 1)."""
    assert_same_poles(force_loop_poles(1.0, 1.0), np.array([-1.0, 0.5]), atol=1e-12)
    assert_same_poles(loop_poles(TS, TS, TS, K_AMB, K_AMB), np.array([-1.0, 0.5]), atol=1e-12)
    assert_same_poles(simulated_poles(1.0, 1.0), np.array([-1.0, 0.5]), atol=1e-12)
    assert not is_asymptotically_stable(1.0, 1.0)


def test_r_equal_one_is_stable_exactly_for_g_above_one() -> None:
    """After (4.28): asymptotic stability "solo per δ1 > Ts (G > 1)"."""
    for G in (0.2, 0.5, 0.9, 0.99, 1.0):
        assert not is_asymptotically_stable(G, 1.0), G
        assert spectral_radius(G, 1.0) >= 1.0 - 1e-12, G
    for G in (1.001, 1.01, 1.5, 7.5, 25.0, 1e3, 1e5):
        assert is_asymptotically_stable(G, 1.0), G


def test_r_equal_one_roots_are_always_real() -> None:
    """After (4.28): "Le radici di tale polinomio sono sempre reali" (Fig. 4.2)."""
    for G in np.geomspace(0.1, 1e5, 200):
        assert np.all(np.abs(force_loop_poles(G, 1.0).imag) == 0.0), G


def test_large_g_poles_tend_to_zero_and_one() -> None:
    """After (4.28): "per G → ∞, z1 → 0 e z2 → 1" (the loop becomes slow).

    The rate, by hand from (4.28): the roots' sum is 1 − 3/(2G) and their product −1/(2G), so
    z2 = 1 − 1/G + O(1/G²) and z1 = −1/(2G) + O(1/G²).
    """
    for G in (1e2, 1e3, 1e4, 1e6):
        z1, z2 = sorted(force_loop_poles(G, 1.0).real)
        assert G * z1 == pytest.approx(-0.5, abs=2.0 / G)
        assert G * (1.0 - z2) == pytest.approx(1.0, abs=2.0 / G)


def test_complementary_sensitivity_has_unit_static_gain() -> None:
    """(4.29) F(z) = (z + 1) / (2GR z² + …), "guadagno statico unitario": with the code's poles
    as the roots of the denominator, F(1) = 2 / (2GR (1 − p1)(1 − p2)) = 1."""
    for G, R in [(1.5, 1.0), (7.5, 0.5), (25.0, 1.0), (25.0, 0.05), (25.0, 10.0), (300.0, 3.0)]:
        p1, p2 = force_loop_poles(G, R)
        gain = 2.0 / (2 * G * R * (1 - p1) * (1 - p2))
        assert gain == pytest.approx(1.0, abs=1e-9), (G, R)


def test_disturbance_gain_at_nyquist_is_60_db() -> None:
    """Fig. 4.6 (caption): with K_amb = 1000 N/m, G = 25, R = 1, S(z) (4.30) reaches 60 dB for
    ω → ∞, i.e. at z = −1. The numerator of (4.30) is K_amb 2R (z − 1)(Gz + 1); the denominator
    is 2GR (z − p1)(z − p2) with the code's poles. Printed to the dB, so checked to ±0.5 dB."""
    G, R = 25.0, 1.0
    p1, p2 = force_loop_poles(G, R)
    z = -1.0
    s = K_AMB * 2 * R * (z - 1) * (G * z + 1) / (2 * G * R * (z - p1) * (z - p2))
    assert 20 * math.log10(abs(s)) == pytest.approx(60.0, abs=0.5)


# -- the root contour over R for G = 25 (Fig. 4.3) and the stability region (Fig. 4.4) --------


def test_overestimated_stiffness_keeps_stability_with_one_pole_tending_to_one() -> None:
    """Fig. 4.3 text: for R ≫ 1 the loop stays asymptotically stable, "uno dei poli che tende
    a 1 per R → ∞". By hand from (4.27), for R → ∞ it becomes z² − (1 − 1/G) z − 1/G
    = (z − 1)(z + 1/G): the other pole tends to −1/G = −0.04."""
    for R in (1.0, 2.0, 10.0, 100.0, 1e4):
        assert is_asymptotically_stable(25.0, R), R
    assert_same_poles(force_loop_poles(25.0, 1e6), np.array([-1 / 25.0, 1.0]), atol=1e-5)
    radii = [spectral_radius(25.0, R) for R in (1.0, 10.0, 100.0, 1e4)]
    assert radii == sorted(radii)  # slower and slower


def test_slight_underestimate_lowers_the_dominant_pole() -> None:
    """Fig. 4.3 text: a light underestimate of K (R < 1) keeps the loop stable and improves
    it, "dovuto alla diminuzione del modulo del polo dominante"."""
    radii = [spectral_radius(25.0, R) for R in (1.0, 0.9, 0.8, 0.6, 0.4, 0.2)]
    assert all(a > b for a, b in pairwise(radii))
    assert radii[-1] < 1.0


def test_strong_underestimate_turns_complex_before_instability() -> None:
    """Fig. 4.3 text: "Per sottostime importanti, i poli prima di raggiungere l'instabilità
    diventano complessi coniugati".

    Where, by hand from (4.27) with G = 25: the discriminant a1² − 4a0 has the sign of
    2704 R² − 296 R + 1, zero at R = (37 ± 20√3)/676, so the poles are complex for
    0.00349 < R < 0.10598; complex poles have |z|² = a0 = (1 − 2R)/(50R), which is 1 at
    R = 1/52 = 0.01923. Going down from R = 1: real, then complex at 0.10598, then unstable
    below 1/52.
    """
    r_complex = (37 + 20 * math.sqrt(3)) / 676
    r_unstable = 1 / 52
    assert np.all(force_loop_poles(25.0, r_complex * 1.001).imag == 0.0)
    assert np.all(force_loop_poles(25.0, r_complex * 0.999).imag != 0.0)
    at_limit = force_loop_poles(25.0, r_unstable)
    assert np.all(at_limit.imag != 0.0)
    np.testing.assert_allclose(np.abs(at_limit), 1.0, atol=1e-12)
    assert is_asymptotically_stable(25.0, r_unstable * 1.001)
    assert not is_asymptotically_stable(25.0, r_unstable * 0.999)
    # scanning down in R, the first complex pair comes before the first unstable pole
    grid = np.geomspace(1.0, 1e-3, 2000)
    first_complex = next(R for R in grid if np.any(force_loop_poles(25.0, R).imag != 0.0))
    first_unstable = next(R for R in grid if not is_asymptotically_stable(25.0, R))
    assert first_complex > first_unstable
    assert first_complex == pytest.approx(r_complex, rel=5e-3)
    assert first_unstable == pytest.approx(r_unstable, rel=5e-3)


@pytest.mark.parametrize("G", [1.01, 2.0, 5.0, 25.0, 100.0, 1000.0])
def test_stability_region_over_g_and_r(G: float) -> None:
    """Fig. 4.4 text: for R > 1 the loop is stable "per tutte le G > 1", and for larger G it is
    stable over a wider range of R < 1.

    The lower end, by hand from (4.27) with Jury's conditions for z² + a1 z + a0: Φ(1) =
    1/(GR) > 0 always, Φ(−1) = 2(1 − 1/G) > 0 iff G > 1, and |a0| < 1 iff R > 1/(2(G + 1)).
    """
    for R in (1.0, 1.5, 10.0, 1e3):
        assert is_asymptotically_stable(G, R), R
    r_min = 1 / (2 * (G + 1))
    assert is_asymptotically_stable(G, r_min * 1.001)
    assert not is_asymptotically_stable(G, r_min * 0.999)


@pytest.mark.parametrize("R", [0.01, 0.1, 0.5, 1.0, 2.0, 100.0])
def test_g_at_most_one_is_never_asymptotically_stable(R: float) -> None:
    """Text on Figs. 4.3–4.4: for G < 1 "sarà sempre presente almeno un polo instabile o al
    limite della stabilità", whatever R. By hand from (4.27), Φ(−1) = 2(1 − 1/G): at G = 1 one
    pole is −1 for every R, and for G < 1 a real pole lies below −1."""
    assert np.min(np.abs(force_loop_poles(1.0, R) + 1.0)) < 1e-9
    assert not is_asymptotically_stable(1.0, R)
    for G in (0.3, 0.7, 0.95):
        assert np.min(force_loop_poles(G, R).real) < -1.0
        assert not is_asymptotically_stable(G, R)


# -- the code's loop against the loop simulated from (4.24)–(4.25) ---------------------------


@pytest.mark.parametrize(
    ("G", "R"), [(1.0, 1.0), (1.5, 1.0), (7.5, 0.5), (25.0, 1.0), (25.0, 0.05), (25.0, 10.0)]
)
def test_poles_of_4_27_are_those_of_the_simulated_loop(G: float, R: float) -> None:
    """With δ2 = Ts (as the thesis assumes for 4.26–4.27) the code's poles are the eigenvalues
    of the one-step map simulated from (4.24) and (4.25)."""
    assert_same_poles(force_loop_poles(G, R), simulated_poles(G, R), atol=1e-9)


@pytest.mark.parametrize(
    ("delta1", "delta2", "K"),
    [(0.03, 0.008, 1000.0), (0.3, 0.02, 1000.0), (0.05, 0.004, 400.0), (0.1, 0.05, 3000.0)],
)
def test_loop_for_any_delta2_is_the_simulated_loop(delta1: float, delta2: float, K: float) -> None:
    """``closed_loop_matrix`` and ``loop_poles`` keep δ2 as it is: both match the simulation
    of (4.24)–(4.25) with the same δ1, δ2, K and K_amb."""
    simulated = simulated_map(TS, delta1, delta2, K, K_AMB)
    np.testing.assert_allclose(
        closed_loop_matrix(TS, delta1, delta2, K, K_AMB), simulated, rtol=1e-12, atol=1e-15
    )
    assert_same_poles(
        loop_poles(TS, delta1, delta2, K, K_AMB), np.linalg.eigvals(simulated), atol=1e-9
    )
