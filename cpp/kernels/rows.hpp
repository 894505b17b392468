// The rows of the stack's most used constraints over u = [q̈; s̈] (the active joints, then
// the path's s̈), written in place: each function fills its constraint's rows of A (zero
// elsewhere) and their bounds. forcectl.constraints documents each; the equation numbers
// are the thesis'.
//
// A constraint's parameters are a struct of named fields (TrackingParams, ForceParams,
// PathLimitsParams here, ClikParams in clik.hpp): the same names in the binding
// (bindings.cpp, def_rw), the stub (forcectl/_kernels.pyi) and the Python constraint that
// owns and fills one (forcectl.constraints.compiled.Param). An unset field is NaN.
#pragma once

#include <Eigen/Dense>
#include <algorithm>

#include "braking.hpp"
#include "types.hpp"

namespace forcectl::kernels {

// The row weights of reference tracking (7.14).
struct TrackingParams {
  double wp = kUnset;  // √Qp, of the position rows
  double wv = kUnset;  // √Qv, of the velocity rows
};

// The force loop (4.14–4.19) and the band it keeps the force in.
struct ForceParams {
  double stiffness = kUnset;  // K [N/m], the estimated contact stiffness
  double delta1 = kUnset;     // δ1 [s], the dominant time constant
  double delta2 = kUnset;     // δ2 [s]
  double lower = kUnset;      // f_lb [N]; lower == upper: a reference
  double upper = kUnset;      // f_ub [N]
};

// The path-abscissa limits (4.67–4.70).
struct PathLimitsParams {
  double sd_max = kUnset;   // ṡ_max [unit of s per s]
  double sdd_max = kUnset;  // s̈_max [unit of s per s²]
};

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
inline void tracking_rows(double Ts, const TrackingParams& p, Eigen::Index first,
                          const VectorIn& x, const VectorIn& xd, const VectorIn& x_ref,
                          const VectorIn& xd_ref, RowsOut A, BoundsOut lo, BoundsOut hi) {
  const Eigen::Index k = x.size();
  const double wp = p.wp, wv = p.wv;
  for (Eigen::Index i = 0; i < k; ++i) {
    A(i, first + i) = wv * Ts;
    A(k + i, first + i) = wp * 0.5 * Ts * Ts;
    lo[i] = hi[i] = wv * (xd_ref[i] - xd[i]);
    lo[k + i] = hi[k + i] = wp * (x_ref[i] - x[i] - Ts * xd[i]);
  }
}

// The normal force (4.16–4.19) between p.lower and p.upper (equal: a reference):
// δ2 δ1 K J_Δ q̈ = f* − f − K (δ2 J_Δ q̇ + δ2 δ1 J̇_Δ q̇ + δ1 J_Δ q̇), with K the estimated
// stiffness, δ1, δ2 the time constants of (4.14), f the measured (or estimated) force.
inline void force_rows(const ForceParams& p, const VectorIn& J_n, double normal_bias,
                       const VectorIn& qd, double f, RowsOut A, BoundsOut lo, BoundsOut hi) {
  const double K = p.stiffness, d1 = p.delta1, d2 = p.delta2;
  A.row(0).head(J_n.size()) = (d2 * d1 * K) * J_n.transpose();  // (4.18)
  const double Jqd = J_n.dot(qd);
  const double offset = -f - K * (d2 * Jqd + d2 * d1 * normal_bias + d1 * Jqd);  // (4.19)
  lo[0] = p.lower + offset;
  hi[0] = p.upper + offset;
}

// Path-abscissa limits 0 <= ṡ <= ṡ_max, |s̈| <= s̈_max (4.67–4.70) on u[n] (s̈); where
// ṡ is outside [0, ṡ_max] by more than a cycle, the nearest allowed s̈.
inline void path_limit_rows(double Ts, double sd, const PathLimitsParams& p, Eigen::Index n,
                            RowsOut A, BoundsOut lo, BoundsOut hi) {
  const double sd_max = p.sd_max, sdd_max = p.sdd_max;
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
