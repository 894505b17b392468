// Second-order closed-loop inverse kinematics on a path (thesis 4.49–4.56), the rows a
// ClosedLoopIK (forcectl.constraints.path_following) holds:
//   [J_A  −G] u = Ġ ṡ − J̇_A q̇ + Kd (G ṡ − J_A q̇) + Kp e,   u = [q̈; s̈],
// with x_ref = [g(s); Φ_ref] (a constant orientation, 5.16), G = [∂g/∂s; 0],
// Ġ ṡ = [∂G/∂s ṡ²; 0] and e = x_ref − x, its angles wrapped to (−π, π].
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "tool_state.hpp"

namespace forcectl::kernels {

// An angle to (−π, π].
inline double wrap_angle(double a) {
  const double two_pi = 2.0 * M_PI;
  double m = std::fmod(M_PI - a, two_pi);
  if (m < 0.0) m += two_pi;
  return M_PI - m;
}

// The CLIK's gains and the normal's reference shift (its rows, which set how many rows it
// has, are the program entry's, fixed when the entry is added).
struct ClikParams {
  double kp = kUnset;     // Kp [1/s²] of ë + Kd ė + Kp e = 0 (4.53)
  double kd = kUnset;     // Kd [1/s]
  double depth = kUnset;  // added to the reference of row x, the normal [m]
};

struct PathPoint {
  Vec3 g, G, dG;  // g(s), ∂g/∂s, ∂G/∂s in the path's frame (4.49–4.51)
  double sd;      // ṡ
};

// The tool's state in the path's frame (ToolStateOut's fields, read).
struct ToolRead {
  const StridedMatrix& J;
  const Vec6 &bias, &x, &xd;
};

// The chosen rows (0–2 x y z, 3–5 the XZX angles) into A (rows × n+1: the active joints,
// then s̈) and b; p.depth is added to the reference of row x (the normal).
inline void clik_rows(const ToolRead& tool, const PathPoint& path, const Vec3& phi_ref,
                      const ClikParams& p, const Indices& rows, RowsOut A, BoundsOut b) {
  const Eigen::Index n = tool.J.cols();
  const double kp = p.kp, kd = p.kd;
  Vec6 x_ref, G, dG_sd;
  x_ref << path.g, phi_ref;
  x_ref[0] += p.depth;
  G << path.G, Vec3::Zero();
  dG_sd << path.dG * (path.sd * path.sd), Vec3::Zero();
  Vec6 e = x_ref - tool.x;
  for (int k = 3; k < 6; ++k) e[k] = wrap_angle(e[k]);
  const Vec6 rhs = dG_sd - tool.bias + kd * (G * path.sd - tool.xd) + kp * e;  // (4.56)
  for (Eigen::Index r = 0; r < rows.size(); ++r) {
    const auto i = rows[r];
    A.row(r).head(n) = tool.J.row(i);  // (4.55)
    A(r, n) = -G[i];
    b[r] = rhs[i];
  }
}

}  // namespace forcectl::kernels
