// The rows of the stack's most used constraints over u = [q̈; s̈] (the active joints, then
// the path's s̈), written in place: each function fills its constraint's rows of A (zero
// elsewhere) and their bounds. forcectl.constraints documents each; the equation numbers
// are the thesis'.
#pragma once

#include <Eigen/Dense>
#include <algorithm>

#include "braking.hpp"
#include "types.hpp"

namespace forcectl::kernels {

// Joint limits with braking (4.43–4.48): q̈ within the band of each joint.
inline void joint_limit_rows(double Ts, const VectorIn& q, const VectorIn& qd,
                             const VectorIn& q_lower, const VectorIn& q_upper,
                             const VectorIn& qd_max, const VectorIn& qdd_max, RowsOut A,
                             BoundsOut lo, BoundsOut hi) {
  const Eigen::Index n = q.size();
  A.leftCols(n).setIdentity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Band b = braking_band(q[i], qd[i], q_lower[i], q_upper[i], qd_max[i], qdd_max[i], Ts);
    lo[i] = b.lower;
    hi[i] = b.upper;
  }
}

// Reference tracking in one level (7.13–7.14) of k coordinates x whose acceleration is
// u[first .. first + k): the velocity rows √Qv Ts ẍ = √Qv (ẋ_ref − ẋ), then the position
// rows √Qp Ts²/2 ẍ = √Qp (x_ref − x − Ts ẋ), from x[k+1] and ẋ[k+1] of (4.34–4.35).
inline void tracking_rows(double Ts, double wp, double wv, Eigen::Index first,
                          const VectorIn& x, const VectorIn& xd, const VectorIn& x_ref,
                          const VectorIn& xd_ref, RowsOut A, BoundsOut lo, BoundsOut hi) {
  const Eigen::Index k = x.size();
  for (Eigen::Index i = 0; i < k; ++i) {
    A(i, first + i) = wv * Ts;
    A(k + i, first + i) = wp * 0.5 * Ts * Ts;
    lo[i] = hi[i] = wv * (xd_ref[i] - xd[i]);
    lo[k + i] = hi[k + i] = wp * (x_ref[i] - x[i] - Ts * xd[i]);
  }
}

// The normal force (4.16–4.19) between f_lo and f_hi (equal: a reference):
// δ2 δ1 K J_Δ q̈ = f* − f − K (δ2 J_Δ q̇ + δ2 δ1 J̇_Δ q̇ + δ1 J_Δ q̇), with K the estimated
// stiffness, δ1, δ2 the time constants of (4.14), f the measured (or estimated) force.
inline void force_rows(double K, double d1, double d2, double f_lo, double f_hi,
                       const VectorIn& J_n, double normal_bias, const VectorIn& qd, double f,
                       RowsOut A, BoundsOut lo, BoundsOut hi) {
  A.row(0).head(J_n.size()) = (d2 * d1 * K) * J_n.transpose();  // (4.18)
  const double Jqd = J_n.dot(qd);
  const double offset = -f - K * (d2 * Jqd + d2 * d1 * normal_bias + d1 * Jqd);  // (4.19)
  lo[0] = f_lo + offset;
  hi[0] = f_hi + offset;
}

// Path-abscissa limits 0 <= ṡ <= ṡ_max, |s̈| <= s̈_max (4.67–4.70) on u[n] (s̈); where
// ṡ is outside [0, ṡ_max] by more than a cycle, the nearest allowed s̈.
inline void path_limit_rows(double Ts, double sd, double sd_max, double sdd_max,
                            Eigen::Index n, RowsOut A, BoundsOut lo, BoundsOut hi) {
  const double lb3 = -sd / Ts, ub3 = (sd_max - sd) / Ts;  // (4.67)
  double l = std::max(lb3, -sdd_max), h = std::min(ub3, sdd_max);  // (4.70)
  if (l > h) l = h = sd < 0.0 ? sdd_max : -sdd_max;
  A(0, n) = 1.0;
  lo[0] = l;
  hi[0] = h;
}

// Joint-velocity minimisation (4.71–4.72): Ts q̈ = −q̇, the velocity at the next sample
// towards zero.
inline void velocity_rows(double Ts, const VectorIn& qd, RowsOut A, BoundsOut lo,
                          BoundsOut hi) {
  const Eigen::Index n = qd.size();
  A.leftCols(n) = Ts * Eigen::MatrixXd::Identity(n, n);
  lo = -qd;
  hi = -qd;
}

}  // namespace forcectl::kernels
