"""The force loop as a discrete system (4.20–4.30): poles, F, S, bandwidth, and a tuning.

With δ2 = Ts, G = δ1/Ts and R = K/K_amb the closed loop of the control law (4.25) on the
contact (4.24) has the characteristic polynomial Φ(z) (4.27). The reference reaches the
force through the complementary sensitivity

    F(z) = (z + 1) / Φ'(z),   Φ'(z) = 2GR z² + (2R − 2GR + 1) z + (1 − 2R)       (4.29)

(Φ' = 2GR·Φ), and a displacement ε_z0 [m] of the surface reaches it through

    S(z) = K_amb · 2R (z − 1)(G z + 1) / Φ'(z)                                   (4.30).

Since Φ'(1) = 2, F(1) = 1 (no static error), and S(1) = 0 (a step of the surface is
rejected). For a ramp ε_z0 = v t, the final-value theorem on S(z) · v Ts z/(z − 1)² gives

    e_∞ = K_amb · 2R (G + 1) v Ts / Φ'(1) = K_amb R (G + 1) Ts v = K (δ1 + Ts) v,

a constant error that depends on the *estimated* stiffness K and on δ1, not on K_amb:
the filter (4.14) asks for (δ1 + δ2) ḟ, and a surface that keeps moving needs ḟ ≠ 0.

Which (G, R) give real poles, by hand from (4.27): the discriminant of Φ' is
4(1 + G)² R² − 4(3G − 1) R + 1 (times 4 G² R² / G² R²), negative between

    R∓(G) = [(3G − 1) ∓ 2 √(2G (G − 1))] / (2 (1 + G)²),

and the Jury conditions of a second-order polynomial reduce to G > 1 and
R > 1 / (2 (G + 1)) (Φ'(1) = 2 > 0 always). Since R− lies below that bound for every
G > 1, the poles are stable and real exactly for G > 1 and R ≥ R+(G): an overestimated
stiffness never makes the loop oscillate, it makes it slow (a pole tends to 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forcectl.stability.poles import force_loop_poles
from forcectl.types import Vector

MONOTONE_TOL = 1e-9
"""A step response counts as monotone when it never falls back by more than this."""


def f_polynomials(G: float, R: float) -> tuple[Vector, Vector]:
    """F(z) (4.29) as numerator and denominator coefficients, highest power first."""
    return np.array([0.0, 1.0, 1.0]), np.array([2 * G * R, 2 * R - 2 * G * R + 1, 1 - 2 * R])


def s_polynomials(G: float, R: float, K_amb: float) -> tuple[Vector, Vector]:
    """S(z) (4.30) [N/m]: numerator K_amb 2R (z − 1)(G z + 1) and the denominator of F."""
    num = K_amb * 2 * R * np.array([G, 1.0 - G, -1.0])  # (z − 1)(G z + 1) = G z² + (1 − G) z − 1
    return num, f_polynomials(G, R)[1]


def frequency_response(num: Vector, den: Vector, omega: Vector, Ts: float) -> np.ndarray:
    """H(e^{jωTs}) at ``omega`` [rad/s]."""
    z = np.exp(1j * np.asarray(omega) * Ts)
    return np.asarray(np.polyval(num, z) / np.polyval(den, z))


def respond(num: Vector, den: Vector, u: Vector) -> Vector:
    """The output of H(z) = num/den (equal lengths, highest power first) to ``u[k]``,
    from rest: a0 y[k] = Σ b_i u[k−i] − Σ_{i≥1} a_i y[k−i]."""
    n = len(den)
    y = np.zeros(len(u))
    for k in range(len(u)):
        acc = sum(num[i] * u[k - i] for i in range(n) if k - i >= 0)
        acc -= sum(den[i] * y[k - i] for i in range(1, n) if k - i >= 0)
        y[k] = acc / den[0]
    return y


def r_complex_bounds(G: float) -> tuple[float, float]:
    """(R−, R+): for G > 1 the poles are complex exactly for R− < R < R+."""
    root = 2 * math.sqrt(2 * G * (G - 1)) if G >= 1 else 0.0
    scale = 2 * (1 + G) ** 2
    return (3 * G - 1 - root) / scale, (3 * G - 1 + root) / scale


def stability_bound(G: float) -> float:
    """The smallest R of a stable loop for G > 1: R > 1 / (2 (G + 1))."""
    return 1.0 / (2.0 * (G + 1.0))


def bandwidth(G: float, R: float, Ts: float, points: int = 4000) -> float | None:
    """The −3 dB frequency of F [Hz], or None when |F| stays above it up to Nyquist.

    |F| is sampled on a logarithmic grid from 10⁻⁴ of Nyquist (10⁻⁸, 10⁻¹² when |F| is
    already below −3 dB there: a slow loop, G R ≳ 3000), and the crossing is interpolated
    in log frequency."""
    nyquist = math.pi / Ts
    for decades in (4, 8, 12):
        omega = np.geomspace(10.0**-decades * nyquist, nyquist, points)
        gain = np.abs(frequency_response(*f_polynomials(G, R), omega, Ts))
        below = np.nonzero(gain < 1 / math.sqrt(2))[0]
        if below.size == 0:
            return None
        i = int(below[0])
        if i > 0:
            break
    if i == 0:
        return float(omega[0] / (2 * math.pi))
    # interpolate log ω against gain between the samples around the crossing
    g0, g1 = gain[i - 1], gain[i]
    w0, w1 = math.log(omega[i - 1]), math.log(omega[i])
    w = w0 + (w1 - w0) * (g0 - 1 / math.sqrt(2)) / (g0 - g1)
    return math.exp(w) / (2 * math.pi)


def step_is_monotone(G: float, R: float) -> bool:
    """Whether F's step response rises to 1 without overshoot or a fall back (no chatter).

    The step response rises exactly when the impulse response h[k] ≥ 0 for every k; with
    real poles p1 ≠ p2 and Φ' = 2GR (z − p1)(z − p2), partial fractions of F give
    h[k] = [(p1 + 1) p1^(k−1) − (p2 + 1) p2^(k−1)] / (2GR (p1 − p2)) for k ≥ 1. Rising and
    tending to F(1) = 1, it never overshoots."""
    poles = force_loop_poles(G, R)
    if np.max(np.abs(poles)) >= 1.0 or np.any(np.abs(poles.imag) > 1e-12):
        return False
    p1, p2 = sorted(poles.real, reverse=True)
    slowest = max(abs(p1), abs(p2))
    n = int(min(200000, max(50, 30 / max(1e-9, 1 - slowest))))
    if p1 - p2 < 1e-9:  # a double root: the recursion instead
        y = respond(*f_polynomials(G, R), np.ones(min(n, 20000)))
        return bool(np.all(np.diff(y) >= -MONOTONE_TOL))
    k = np.arange(n, dtype=float)
    h = ((p1 + 1) * p1**k - (p2 + 1) * np.sign(p2) ** k * np.abs(p2) ** k) / (2 * G * R * (p1 - p2))
    return bool(np.all(h >= -MONOTONE_TOL))


@dataclass(frozen=True)
class LoopAnalysis:
    """One force loop: G = δ1/Ts, R = K/K_amb, with δ2 = Ts."""

    G: float
    R: float
    Ts: float
    """[s]"""
    K_amb: float
    """[N/m]"""
    poles: np.ndarray

    @classmethod
    def of(cls, G: float, R: float, Ts: float = 0.004, K_amb: float = 1000.0) -> LoopAnalysis:
        return cls(G, R, Ts, K_amb, force_loop_poles(G, R))

    @property
    def stable(self) -> bool:
        return self.spectral_radius < 1.0 - 1e-9

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.poles)))

    @property
    def real(self) -> bool:
        return bool(np.all(np.abs(self.poles.imag) <= 1e-12))

    @property
    def static_gain(self) -> float:
        """F(1) (4.29)."""
        num, den = f_polynomials(self.G, self.R)
        return float(np.polyval(num, 1.0) / np.polyval(den, 1.0))

    @property
    def bandwidth(self) -> float | None:
        """−3 dB frequency of F [Hz] (None: above Nyquist, or the loop is unstable)."""
        return bandwidth(self.G, self.R, self.Ts) if self.stable else None

    @property
    def nyquist(self) -> float:
        """1 / (2 Ts) [Hz]."""
        return 1.0 / (2.0 * self.Ts)

    def ramp_error(self, rate: float) -> float:
        """Steady force error [N] of a surface moving at ``rate`` [m/s] (4.30):
        K (δ1 + Ts) v = K_amb R (G + 1) Ts v."""
        return self.K_amb * self.R * (self.G + 1.0) * self.Ts * rate

    def step_response(self, cycles: int) -> Vector:
        """F's response to a unit step of the force reference."""
        return respond(*f_polynomials(self.G, self.R), np.ones(cycles))

    def disturbance_response(self, displacement: Vector) -> Vector:
        """The force [N] a surface displacement ε_z0[k] [m] causes, through S (4.30)."""
        return respond(*s_polynomials(self.G, self.R, self.K_amb), displacement)


@dataclass(frozen=True)
class Tuning:
    """δ1 and K for a contact whose stiffness is only known to lie in a range."""

    delta1: float
    """[s]"""
    K: float
    """[N/m]"""
    K_amb_range: tuple[float, float]
    """[N/m]"""
    bandwidth_range: tuple[float | None, float | None]
    """F's bandwidth [Hz] at the stiffest and at the softest contact (None: above Nyquist)."""


def well_behaved(G: float, R: float) -> bool:
    """Stable, real poles and a monotone step response: no oscillation, no chatter, no
    overshoot of the force reference (the contact peak)."""
    loop = LoopAnalysis.of(G, R)
    return loop.stable and loop.real and step_is_monotone(G, R)


def _ratios(K: float, K_amb_range: tuple[float, float], n: int = 9) -> Vector:
    lo, hi = K_amb_range
    return K / np.geomspace(hi, lo, n)


def recommend(
    Ts: float,
    K_amb_range: tuple[float, float],
    K: float | None = None,
    G_grid: Vector | None = None,
) -> Tuning | None:
    """δ1 (and, unless given, K) that keep the force loop well behaved (``well_behaved``)
    for every K_amb in the range, or None if no δ1 on the grid does.

    With K given: the smallest such δ1, which is the fastest loop (F's bandwidth falls as
    G grows). With K free: for each δ1 the smallest such K (R large is slow, 4.27),
    searched from the real-pole boundary R+(G) at the stiffest contact up by 10 % steps;
    of those pairs, the one whose worst bandwidth over the range is the highest (a δ1 too
    close to Ts needs so large a K to stop chattering that it is slower).
    """
    grid = G_grid if G_grid is not None else np.geomspace(1.05, 2000.0, 120)
    best: Tuning | None = None
    for G in (float(g) for g in grid):
        if K is not None:
            if all(well_behaved(G, float(r)) for r in _ratios(K, K_amb_range)):
                return _tuning(G, K, Ts, K_amb_range)
            continue
        found = _smallest_stiffness(G, K_amb_range)
        if found is None:
            continue
        tuning = _tuning(G, found, Ts, K_amb_range)
        if best is None or _worst(tuning) > _worst(best):
            best = tuning
    return best


def _smallest_stiffness(G: float, K_amb_range: tuple[float, float]) -> float | None:
    R = max(r_complex_bounds(G)[1], stability_bound(G))
    for _ in range(60):
        candidate = 1.1 * R * K_amb_range[1]
        if all(well_behaved(G, float(r)) for r in _ratios(candidate, K_amb_range)):
            return candidate
        R *= 1.1
    return None


def _worst(tuning: Tuning) -> float:
    """The lowest bandwidth over the range [Hz] (above Nyquist counts as infinite)."""
    return min(math.inf if b is None else b for b in tuning.bandwidth_range)


def _tuning(G: float, K: float, Ts: float, K_amb_range: tuple[float, float]) -> Tuning:
    lo, hi = K_amb_range
    stiff = LoopAnalysis.of(G, K / hi, Ts, hi).bandwidth
    soft = LoopAnalysis.of(G, K / lo, Ts, lo).bandwidth
    return Tuning(G * Ts, K, K_amb_range, (stiff, soft))
