// XZX Euler angles Φ = (φ, θ, ψ), R = Rx(φ) Rz(θ) Rx(ψ), and the analytic-Jacobian map of
// thesis eq. 5.3 (the same definitions as forcectl.model.euler).
#pragma once

#include <cmath>

#include "types.hpp"

namespace forcectl::kernels {

// Angles with θ in [0, π].
inline Vec3 xzx_from_matrix(const Mat3& R) {
  const double theta = std::atan2(std::hypot(R(1, 0), R(2, 0)), R(0, 0));
  return {std::atan2(R(2, 0), R(1, 0)), theta, std::atan2(R(0, 2), -R(0, 1))};
}

// T(Φ) of (5.3): Φ̇ = T ω (ω in the reference frame); singular where sin θ = 0.
inline Mat3 analytic_map(const Vec3& phi) {
  const double cf = std::cos(phi[0]), sf = std::sin(phi[0]);
  const double ct = std::cos(phi[1]), st = std::sin(phi[1]);
  Mat3 T;
  T << 1.0, -cf * ct / st, -sf * ct / st,  //
      0.0, -sf, cf,                         //
      0.0, cf / st, sf / st;
  return T;
}

// Ṫ = −T Ė T, with Ė = ∂E/∂φ φ̇ + ∂E/∂θ θ̇ and E = T⁻¹ (ω = E Φ̇).
inline Mat3 analytic_map_rate(const Vec3& phi, const Vec3& phi_dot, const Mat3& T) {
  const double cf = std::cos(phi[0]), sf = std::sin(phi[0]);
  const double ct = std::cos(phi[1]), st = std::sin(phi[1]);
  const double df = phi_dot[0], dt = phi_dot[1];
  Mat3 dE;
  dE << 0.0, 0.0, -st * dt,                         //
      0.0, -cf * df, -sf * st * df + cf * ct * dt,  //
      0.0, -sf * df, cf * st * df + sf * ct * dt;
  return -T * dE * T;
}

}  // namespace forcectl::kernels
