// The cheap test every level of a hierarchical problem is put to when it is built
// (forcectl.solvers.problem): the rows every backend takes.
#pragma once

#include <Eigen/Dense>
#include <limits>

namespace forcectl::kernels {

using AnyMatrix =
    Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using AnyVector = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<Eigen::Dynamic>>;

// True for matching shapes, lower <= upper row by row (false for NaN and for an empty
// band), no +inf lower and no -inf upper (the only infinite bounds that leaves are the
// one-sided rows' -inf lower and +inf upper), and A finite. It says only whether: the
// caller names what is wrong.
inline bool rows_valid(const AnyMatrix& A, const AnyVector& lower, const AnyVector& upper) {
  const auto rows = A.rows();
  if (lower.size() != rows || upper.size() != rows) return false;
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < rows; ++i) {
    if (!(lower[i] <= upper[i]) || lower[i] == inf || upper[i] == -inf) return false;
  }
  return A.allFinite();
}

}  // namespace forcectl::kernels
