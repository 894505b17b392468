// The sensorless force estimate's per-cycle arithmetic (thesis ch. 6): joint friction
// (6.11) and the damped least-squares wrench of the observer's residuals (6.10), as
// forcectl.estimation.friction and .conditioning define them.
#pragma once

#include <Eigen/Dense>
#include <algorithm>

namespace forcectl::kernels {

// fr(q̇) of one joint (6.11), θ = (d_p, tc_p, d_n, tc_n): d_p q̇ + tc_p above the band b,
// d_n q̇ − tc_n below −b, and inside it the line between the two values at ±b.
inline double friction_torque(double qd, const double* theta, double band) {
  const double d_p = theta[0], tc_p = theta[1], d_n = theta[2], tc_n = theta[3];
  if (qd > band) return d_p * qd + tc_p;
  if (qd < -band) return d_n * qd - tc_n;
  const double w = (qd + band) / (2.0 * band);
  return w * (d_p * band + tc_p) + (1.0 - w) * (-d_n * band - tc_n);
}

// f with Jᵀ f ≈ r in least squares (6.10): J = U S Vᵀ, f = U S⁺ Vᵀ r, where a singular
// value σ below sigma_min gets σ / sigma_min² instead of 1/σ (damped: continuous at
// sigma_min, never above 1/sigma_min, 0 for σ = 0).
template <typename MatrixJ, typename VectorR, typename VectorF>
inline void external_wrench(const MatrixJ& J, const VectorR& r, double sigma_min, VectorF&& f) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd gain(s.size());
  const double floor2 = sigma_min * sigma_min;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    gain[i] = s[i] > 0.0 ? s[i] / (s[i] * s[i] + std::max(floor2 - s[i] * s[i], 0.0)) : 0.0;
  f = svd.matrixU() * gain.cwiseProduct(svd.matrixV().transpose() * r);
}

}  // namespace forcectl::kernels
