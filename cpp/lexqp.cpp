// The strict hierarchical least-squares solver behind the `hqp` backend (see lexqp.hpp).
#include "lexqp.hpp"

#include <algorithm>
#include <cmath>

#include "level_problem.hpp"
#include "linalg.hpp"

namespace forcectl {
namespace {

constexpr double kSlackTol = 1e-9;  // a slack above 1e-9 (1 + |value|) freezes its row
constexpr double kLiveTol = 1e-12;  // a kept row this small in range Z no longer varies

using detail::holds;
using detail::LevelProblem;
using detail::null_basis;

}  // namespace

void LexQP::residuals(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
                      const Eigen::Ref<const Vector>& upper, const std::vector<int>& ends,
                      const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> out) {
  const Vector y = A * x;
  int first = 0;
  for (size_t i = 0; i < ends.size(); ++i) {
    double sum = 0.0;
    for (int j = first; j < ends[i]; ++j) {
      const double v = std::max(lower[j] - y[j], 0.0) + std::max(y[j] - upper[j], 0.0);
      sum += v * v;
    }
    out[static_cast<Eigen::Index>(i)] = std::sqrt(sum);
    first = ends[i];
  }
}

bool LexQP::same_shape(int n, const std::vector<int>& ends) const {
  return memory_n_ == n && memory_ends_ == ends && memory_.size() == ends.size() + 1;
}

Status LexQP::solve(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
                    const Eigen::Ref<const Vector>& upper, const std::vector<int>& ends,
                    Eigen::Ref<Vector> x) {
  const int n = static_cast<int>(A.cols());
  const int m = static_cast<int>(A.rows());
  counters_ = SolveCounters{};
  if (!(warm_start && same_shape(n, ends))) {
    memory_.assign(ends.size() + 1, LevelMemory{});
    memory_ends_ = ends;
    memory_n_ = n;
  }
  x_ = Vector::Zero(n);
  Z_ = Matrix::Identity(n, n);
  kept_.C.resize(m, n);
  kept_.CZ.resize(m, n);
  kept_.lower.resize(m);
  kept_.upper.resize(m);
  kept_.id.assign(m, -1);
  kept_.count = 0;
  int first = 0;
  for (size_t i = 0; i < ends.size(); ++i) {
    const int last = ends[i];
    if (Z_.cols() == 0) break;
    if (last > first) {
      const Status s = level(A.middleRows(first, last - first), lower.segment(first, last - first),
                             upper.segment(first, last - first), first, memory_[i], false);
      if (s != Status::kOptimal) return s;
    }
    first = last;
  }
  if (Z_.cols() > 0) {
    // the least-norm tie-break: x itself towards 0, as one more level of equalities
    const RowMatrix I = RowMatrix::Identity(n, n);
    const Vector zero = Vector::Zero(n);
    const Status s = level(I, zero, zero, -1, memory_.back(), true);
    if (s != Status::kOptimal) return s;
  }
  if (!x_.allFinite()) return Status::kNonFinite;
  x = x_;
  return Status::kOptimal;
}

Status LexQP::level(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
                    const Eigen::Ref<const Vector>& upper, int first_row, LevelMemory& memory,
                    bool least_norm) {
  const Eigen::Index m = A.rows(), r = Z_.cols();
  const Matrix M = A * Z_;
  const Vector y0 = A * x_;
  const Vector lo = lower - y0, hi = upper - y0;
  std::vector<char> eq(m);
  for (Eigen::Index j = 0; j < m; ++j) eq[j] = lower[j] == upper[j];

  // the kept rows that still vary in range Z, as constraints on d, widened to hold d = 0
  std::vector<int> live;
  const auto CZ = kept_.CZ.topLeftCorner(kept_.count, r);
  if (kept_.count) {
    for (int i = 0; i < kept_.count; ++i)
      if (CZ.row(i).norm() > kLiveTol * (1.0 + kept_.C.row(i).norm())) live.push_back(i);
  }
  const Eigen::Index k = static_cast<Eigen::Index>(live.size());
  Matrix K(k, r);
  Vector klo(k), khi(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const int row = live[i];
    K.row(i) = CZ.row(row);
    const double value = kept_.C.row(row).dot(x_);
    klo[i] = std::min(kept_.lower[row] - value, 0.0);
    khi[i] = std::max(kept_.upper[row] - value, 0.0);
  }

  LevelProblem problem(M, lo, hi, eq, K, klo, khi);
  bool met = true;  // every row holds at d = 0: nothing to solve
  for (Eigen::Index j = 0; j < m && met; ++j) met = holds(y0[j], lower[j], upper[j]);
  Vector d = Vector::Zero(r);
  std::vector<int8_t> side(m, 0);
  std::vector<std::pair<int, int8_t>> held;
  if (!met) {
    ++counters_.levels_solved;
    bool solved = false;
    const bool remembered =
        warm_start && memory.valid && static_cast<Eigen::Index>(memory.side.size()) == m;
    if (remembered && memory.skip > 0) {
      --memory.skip;
    } else if (remembered) {
      // the remembered working set, its kept rows found by their global row index
      std::vector<int> held_local;
      std::vector<int8_t> held_sides;
      bool found = true;
      for (const auto& [id, s] : memory.held) {
        const auto at = std::find_if(live.begin(), live.end(),
                                     [&](int row) { return kept_.id[row] == id; });
        if (at == live.end()) {
          found = false;
          break;
        }
        held_local.push_back(static_cast<int>(at - live.begin()));
        held_sides.push_back(s);
      }
      solved = found && problem.solve_warm(memory.side, held_local, held_sides);
      ++(solved ? counters_.warm_accepted : counters_.warm_rejected);
      memory.misses = solved ? 0 : memory.misses + 1;
      if (memory.misses >= 2) memory.skip = 1 << std::min(memory.misses - 1, 5);
    }
    if (!solved && !problem.solve_cold(counters_.iterations)) return Status::kIterationLimit;
    d = problem.d();
    side = problem.side();
    for (int i : problem.held()) held.emplace_back(kept_.id[live[i]], problem.held_side(i));
  }
  memory.side = side;
  memory.held = held;
  memory.valid = true;

  x_ += Z_ * d;
  if (least_norm) return Status::kOptimal;
  // freeze the equality rows and the rows left with slack (3.14); keep the others (3.15)
  const Vector y = M * d;
  std::vector<int> frozen;
  for (Eigen::Index j = 0; j < m; ++j) {
    const double slack = y[j] - std::clamp(y[j], lo[j], hi[j]);
    const double value = y0[j] + y[j];
    if (eq[j] || std::abs(slack) > kSlackTol * (1.0 + std::abs(value))) {
      frozen.push_back(static_cast<int>(j));
    } else if (std::isfinite(lower[j]) || std::isfinite(upper[j])) {
      const int at = kept_.count++;
      kept_.C.row(at) = A.row(j);
      kept_.CZ.row(at).head(r) = M.row(j);
      kept_.lower[at] = lower[j];
      kept_.upper[at] = upper[j];
      kept_.id[at] = first_row + static_cast<int>(j);
    }
  }
  if (!frozen.empty()) {
    Matrix F(frozen.size(), r);
    for (size_t i = 0; i < frozen.size(); ++i) F.row(i) = M.row(frozen[i]);
    const Matrix basis = null_basis(F);
    Z_ = Z_ * basis;  // and the kept rows into the new coordinates, r x r' instead of n x r'
    kept_.CZ.topLeftCorner(kept_.count, basis.cols()) =
        (kept_.CZ.topLeftCorner(kept_.count, r) * basis).eval();
  }
  return Status::kOptimal;
}

}  // namespace forcectl
