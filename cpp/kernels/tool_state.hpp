// The tool in a still task frame (thesis 5.4, 5.14–5.15): x = [p; Φ_xzx], the analytic
// Jacobian J_A over the active joints, ẋ = J_A q̇ and J̇_A q̇ (what forcectl.model.frames'
// ToolState holds).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <utility>

#include "xzx.hpp"

namespace forcectl::kernels {

// A world point in a frame (frame_p, frame_R) (5.5).
inline Vec3 point_in_frame(const Vec3& p, const Vec3& frame_p, const Mat3& frame_R) {
  return frame_R.transpose() * (p - frame_p);
}

// A world pose (p, R) in a frame (frame_p, frame_R): the position (5.5) and the rotation
// relative to the frame (5.14).
inline std::pair<Vec3, Mat3> in_frame(const Vec3& p, const Mat3& R, const Vec3& frame_p,
                                      const Mat3& frame_R) {
  return {point_in_frame(p, frame_p, frame_R), frame_R.transpose() * R};
}

// Where a ToolState is written: the caller's arrays (row-major, as numpy makes them).
struct ToolStateOut {
  Eigen::Ref<Vec6> x;              // position in the frame [m], then the XZX angles [rad]
  Eigen::Ref<Vec6> xd;             // J_A q̇
  Eigen::Ref<Jacobian> J;          // J_A, 6 × active joints (5.15)
  Eigen::Ref<Vec6> bias;           // J̇_A q̇: the rate of x with q̈ = 0
  Eigen::Ref<RowMatrix3> rotation; // the tool's rotation in the frame (5.14)
};

// From the tool's world pose (p, R), its geometric Jacobian J (6 × all joints, world-
// aligned), J̇ q̇ (`a`), the frame's world pose and the active joints' velocities.
inline void tool_state(const Vec3& p, const Mat3& R, const StridedMatrix& J,
                       const Indices& active, const Vec6& a, const Vec3& frame_p,
                       const Mat3& frame_R, const StridedVector& qd, ToolStateOut out) {
  const Eigen::Index n = active.size();
  const Mat3 Rf = frame_R.transpose();
  const auto [position, R_rel] = in_frame(p, R, frame_p, frame_R);
  out.rotation = R_rel;
  const Vec3 phi = xzx_from_matrix(R_rel);
  const Mat3 T = analytic_map(phi);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_active(6, n);
  for (Eigen::Index k = 0; k < n; ++k) J_active.col(k) = J.col(active[k]);
  out.J.topRows<3>() = Rf * J_active.topRows<3>();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> Jw = Rf * J_active.bottomRows<3>();
  out.J.bottomRows<3>() = T * Jw;  // (5.4), (5.15)
  const Vec3 omega = Jw * qd;
  const Mat3 T_dot = analytic_map_rate(phi, T * omega, T);
  out.bias.head<3>() = Rf * a.head<3>();
  out.bias.tail<3>() = T * (Rf * a.tail<3>()) + T_dot * omega;
  out.x.head<3>() = position;
  out.x.tail<3>() = phi;
  out.xd = out.J * qd;
}

// The tool point along the surface normal n (x of the surface frame, 4.7 and 5.13): its
// penetration n·(p − p_s) [m], J_Δ = nᵀ J_v over the active joints (into J_n) and
// J̇_Δ q̇ = n·a_v. Returns (depth, J̇_Δ q̇).
inline std::pair<double, double> normal_kinematics(const Vec3& p, const Vec3& n,
                                                   const Vec3& surface_p,
                                                   const StridedMatrix& J,
                                                   const Indices& active, const Vec6& a,
                                                   Eigen::Ref<Eigen::VectorXd> J_n) {
  for (Eigen::Index k = 0; k < active.size(); ++k)
    J_n[k] = n.dot(J.col(active[k]).head<3>());
  return {n.dot(p - surface_p), n.dot(a.head<3>())};
}

}  // namespace forcectl::kernels
