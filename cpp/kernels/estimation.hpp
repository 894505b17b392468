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
// sigma_min, never above 1/sigma_min, 0 for σ = 0). Since Vᵀ r = S⁻¹ Uᵀ (J r), that is
// f = U diag(1 / max(σ², sigma_min²)) Uᵀ (J r), from the eigenvectors U and eigenvalues
// σ² of the small symmetric J Jᵀ: a third of the time of an SVD of J, and J Jᵀ's squared
// condition only matters below sigma_min, where the damping bounds it.
template <typename MatrixJ, typename VectorR, typename VectorF>
inline void external_wrench(const MatrixJ& J, const VectorR& r, double sigma_min, VectorF&& f) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J * J.transpose());
  const Eigen::MatrixXd& U = eig.eigenvectors();
  const double floor2 = sigma_min * sigma_min;
  Eigen::VectorXd c = U.transpose() * (J * r);
  for (Eigen::Index i = 0; i < c.size(); ++i) c[i] /= std::max(eig.eigenvalues()[i], floor2);
  f = U * c;
}

}  // namespace forcectl::kernels
