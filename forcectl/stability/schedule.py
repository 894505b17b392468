"""δ1 scheduled online inside the well-behaved region of the force loop (4.27–4.29).

With δ2 = Ts, G = δ1/Ts and R = K/K_amb, the loop's poles are stable and real exactly for
G > 1 and R ≥ R+(G) (``force_loop.r_complex_bounds``: the real-pole boundary). R+ rises
from 1/4 at G = 1 to its peak 1/2 at G = 2 and falls as (3 + 2√2) / (2G) beyond: a slower
loop (larger δ1) tolerates a larger *under*-estimate of the stiffness. Real poles are not
enough below G = 2: a pole near −1 there makes F's step response fall back (chatter,
R = 1 needs G ≳ 1.46, R = 1/2 needs G = 2); for G ≥ 2 every R ≥ R+(G) has a monotone step
(``force_loop.step_is_monotone``, checked on a grid by the tests). So the schedule keeps

    G ≥ 2    and    R_min = K / K_high ≥ R+(G),

where the row uses the stiffness K (the estimate K̂) and the true stiffness is known only
to lie in [K_low, K_high] (the estimate's confidence interval): every stiffness in it is
then well behaved (an over-estimate, R > 1, only slows the loop). Of the δ1 that do, the
schedule takes the one of the bandwidth goal at R = 1, or the smallest safe one when the
goal's is not (a wide interval asks a slower loop).

One bound (4.27) does not have, the arm's: a force step e on a contact of stiffness K
asks the tool to move e/K along the normal, f following (4.14) as f* − e exp(−t/δ1) (δ2
≪ δ1), so braking at e/(K δ1²) at the start of that approach. Where the arm cannot (its
normal acceleration a_n at most Σ |J_n,i| q̈_max,i), the joints saturate, the tool arrives
too fast and the force overshoots: the thesis' δ1 = 0.03 s at 100 N/m asks 30 mm of
press-in and overshot by 0.66 N on Baxter (a_n = 3.8 m/s²). So the schedule also keeps

    δ1 ≥ √(e / (K_low a_n)),

at the softest stiffness of the interval (the most motion): 0.089 s at 100 N/m, 0.028 s
at 1000 N/m (below the thesis' 0.03 s: the nominal task is unchanged).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forcectl.stability.force_loop import bandwidth, r_complex_bounds
from forcectl.stability.poles import characteristic_coefficients

G_MIN = 2.0
"""The smallest G the schedule uses: R+ peaks at G = 2 (module docstring)."""
_G_TABLE = np.geomspace(G_MIN, 1e6, 600)
_R_TABLE = np.array([r_complex_bounds(float(g))[1] for g in _G_TABLE])
"""R+(G) on the table's G, decreasing: ``safe_gain`` inverts it."""
MARGIN = 1.02
"""The schedule keeps R_min ≥ MARGIN · R+(G): a pole pair 2 % inside the real axis."""


def safe_gain(R_min: float) -> float:
    """The smallest G ≥ 2 with R+(G) ≤ R_min / MARGIN: the fastest loop whose poles stay
    real for every R ≥ R_min (beyond the table, R+ ≈ (3 + 2√2) / (2G))."""
    ratio = R_min / MARGIN
    if ratio >= _R_TABLE[0]:
        return G_MIN
    if ratio <= _R_TABLE[-1]:
        return (3.0 + 2.0 * math.sqrt(2.0)) / (2.0 * ratio)
    # R+ decreasing in G: interpolate log G against log R+ (both monotone)
    return float(np.exp(np.interp(math.log(ratio), np.log(_R_TABLE[::-1]), np.log(_G_TABLE[::-1]))))


def fastest_bandwidth(Ts: float) -> float:
    """F's bandwidth [Hz] at G = 2, R = 1: the fastest goal the schedule can meet."""
    result = bandwidth(G_MIN, 1.0, Ts)
    assert result is not None  # below Nyquist at G = 2
    return result


def goal_gain(goal: float, Ts: float) -> float:
    """The G ≥ 2 whose F has the bandwidth ``goal`` [Hz] at R = 1 (F's bandwidth falls as G
    grows: bisection in log G); ``ValueError`` when the goal is above Nyquist or above what
    G = 2 gives."""
    nyquist = 1.0 / (2.0 * Ts)
    if goal >= nyquist:
        raise ValueError(
            f"bandwidth goal {goal:g} Hz is at or above Nyquist, 1/(2 Ts) = {nyquist:g} Hz "
            f"for a cycle of {Ts:g} s"
        )
    fastest = fastest_bandwidth(Ts)
    if goal > fastest:
        raise ValueError(
            f"bandwidth goal {goal:g} Hz is above {fastest:.3g} Hz, the fastest force loop "
            f"without chatter at this cycle time (δ1 = {G_MIN:g} Ts = {G_MIN * Ts:g} s, 4.29)"
        )
    lo, hi = math.log(G_MIN), math.log(1e7)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        b = bandwidth(math.exp(mid), 1.0, Ts)
        if b is not None and b > goal:
            lo = mid
        else:
            hi = mid
    return math.exp(hi)


@dataclass(slots=True)
class Scheduled:
    """One cycle's schedule: δ1 [s] and the worst pole radius over the interval."""

    delta1: float
    pole_radius: float
    """max |p| of (4.27) over R in [K/K_high, K/K_low], at one of its ends (in the
    real-pole region the radius grows with R: at K/K_low, the slowest loop)."""


class Delta1Schedule:
    """δ1 for a stiffness K used by the rows and an interval [K_low, K_high] of the true
    stiffness: the goal's G, or the smallest safe one when it is larger (the module)."""

    def __init__(self, Ts: float, goal: float) -> None:
        self.Ts = Ts
        self.goal = goal
        """The bandwidth goal [Hz] at R = 1."""
        self.G_goal = goal_gain(goal, Ts)

    def at(
        self, K: float, K_low: float, K_high: float, step: float = 0.0, reach: float = math.inf
    ) -> Scheduled:
        """δ1 for the rows' K [N/m] and the interval [K_low, K_high] [N/m]; ``step`` [N]
        the force change the row may be asked, ``reach`` [m/s²] the arm's normal
        acceleration (the module: δ1 ≥ √(step / (K_low reach)))."""
        G = max(self.G_goal, safe_gain(K / K_high), math.sqrt(step / (K_low * reach)) / self.Ts)
        return Scheduled(G * self.Ts, max(pole_radius(G, K / K_high), pole_radius(G, K / K_low)))


def pole_radius(G: float, R: float) -> float:
    """max |p| over the roots of Φ(z) = z² + a1 z + a0 (4.27), in closed form (a cycle's
    cost: ``np.roots`` takes 20 µs)."""
    _, a1, a0 = characteristic_coefficients(G, R)
    disc = a1 * a1 - 4.0 * a0
    if disc < 0.0:  # a complex pair: |p|² = a0
        return math.sqrt(a0)
    root = math.sqrt(disc)
    return max(abs(-a1 + root), abs(-a1 - root)) / 2.0
