// Joint position, velocity and acceleration bounds on q̈ with braking (thesis 4.31–4.48),
// per joint, as forcectl.constraints.joint_limits documents them.
#pragma once

#include <algorithm>
#include <cmath>

namespace forcectl::kernels {

// Largest q̈ keeping q[k+1] + max(q̇[k+1], 0)² / (2 a) <= q_sup (4.38, 4.43): the larger
// root of (4.43) while q̇[k+1] = 0 is still admissible (q + Ts q̇ / 2 <= q_sup), else the
// linear bound q[k+1] <= q_sup.
inline double position_upper_bound(double q, double qd, double q_sup, double a, double Ts) {
  if (q + 0.5 * Ts * qd > q_sup) return 2.0 * (q_sup - q - Ts * qd) / (Ts * Ts);
  const double A2 = Ts * Ts / (2.0 * a);
  const double B = Ts * qd / a + Ts * Ts / 2.0;
  const double C = q - q_sup + Ts * qd + qd * qd / (2.0 * a);
  const double sq = std::sqrt(std::max(B * B - 4.0 * A2 * C, 0.0));
  // the larger root, in the form without cancellation for either sign of B
  if (B >= 0.0) return -2.0 * C / std::max(B + sq, 1e-300);
  return (-B + sq) / (2.0 * A2);
}

struct Band {
  double lower, upper;
};

// (4.43)–(4.47) combined by (4.48). Where the position/velocity band and the acceleration
// bound do not overlap (a state no single cycle can save), the acceleration bound wins and
// the row is pinned to the admissible acceleration nearest to the position/velocity band.
inline Band braking_band(double q, double qd, double q_inf, double q_sup, double v, double a,
                         double Ts) {
  const double ub1 = position_upper_bound(q, qd, q_sup, a, Ts);     // (4.43)
  const double lb2 = -position_upper_bound(-q, -qd, -q_inf, a, Ts);  // (4.44), mirrored
  const double ub3 = (v - qd) / Ts;                                  // (4.45)
  const double lb3 = -(v + qd) / Ts;                                 // (4.46)
  const double lo_pv = std::max(lb2, lb3), hi_pv = std::min(ub1, ub3);
  Band band{std::max(lo_pv, -a), std::min(hi_pv, a)};  // (4.48)
  if (band.lower > band.upper) {
    const double nearest = lo_pv > a ? lo_pv : hi_pv;
    const double target = hi_pv < lo_pv ? 0.5 * (lo_pv + hi_pv) : nearest;
    band.lower = band.upper = std::min(std::max(target, -a), a);
  }
  return band;
}

}  // namespace forcectl::kernels
