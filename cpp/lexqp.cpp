// The strict hierarchical least-squares solver behind the `hqp` backend (see lexqp.hpp).
#include "lexqp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forcectl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFeasTol = 1e-9;   // a row within 1e-9 (1 + |value|) of its band holds
constexpr double kSlackTol = 1e-9;  // a slack above 1e-9 (1 + |value|) freezes its row
constexpr double kLiveTol = 1e-12;  // a kept row this small in range Z no longer varies

using QR = Eigen::ColPivHouseholderQR<Matrix>;

// Numerical rank of a pivoted QR: pivots above kRankRtol * max(1, largest pivot).
int numeric_rank(const QR& qr) {
  const Matrix& R = qr.matrixQR();
  const Eigen::Index p = std::min(R.rows(), R.cols());
  if (p == 0) return 0;
  const double tol = LexQP::kRankRtol * std::max(1.0, std::abs(R(0, 0)));
  int rank = 0;
  while (rank < p && std::abs(R(rank, rank)) > tol) ++rank;
  return rank;
}

// Orthonormal basis (columns) of null(M), M of r columns: from a pivoted QR of M^T.
Matrix null_basis(const Matrix& M) {
  const Eigen::Index r = M.cols();
  if (M.rows() == 0) return Matrix::Identity(r, r);
  QR qr(M.transpose());
  const int rank = numeric_rank(qr);
  Matrix Q = qr.householderQ();
  return Q.rightCols(r - rank);
}

// The least-norm minimiser of ||B y - b||: a pivoted QR B P = Q [R1 R2] of numerical rank
// k (numeric_rank); at full column rank the solution is unique, else the least-norm
// solution of [R1 R2] z = (Q^T b)_k comes from a QR of its transpose (a complete
// orthogonal decomposition).
Vector lstsq(const Matrix& B, const Vector& b) {
  Vector y = Vector::Zero(B.cols());
  if (B.rows() == 0 || B.cols() == 0) return y;
  QR qr(B);
  const int rank = numeric_rank(qr);
  if (rank == 0) return y;
  const Vector c = (qr.householderQ().adjoint() * b).head(rank);
  if (rank == B.cols()) {
    y = qr.matrixQR().topLeftCorner(rank, rank).triangularView<Eigen::Upper>().solve(c);
    return qr.colsPermutation() * y;
  }
  const Matrix T = qr.matrixQR().topRows(rank).triangularView<Eigen::Upper>();
  Eigen::HouseholderQR<Matrix> lq(T.transpose());  // T^T = Q2 R2, R2 (rank x rank)
  const Vector u = lq.matrixQR()
                       .topLeftCorner(rank, rank)
                       .triangularView<Eigen::Upper>()
                       .transpose()
                       .solve(c);
  y.head(rank) = u;
  return qr.colsPermutation() * (lq.householderQ() * y);
}

// The null space of the held rows K_W (w x r): an orthonormal basis N, computed from K_W
// by a pivoted QR of K_W^T, or updated when one row is held (a Householder reflection
// of N, O(r q) instead of a new factorisation).
class HeldNullSpace {
 public:
  // From scratch; false when the rows are not numerically independent.
  bool compute(const Matrix& Kw) {
    const Eigen::Index r = Kw.cols();
    if (Kw.rows() == 0) {
      N_ = Matrix::Identity(r, r);
      return true;
    }
    QR qr(Kw.transpose());
    const int rank = numeric_rank(qr);
    Matrix Q = qr.householderQ();
    N_ = Q.rightCols(r - rank);
    return rank == Kw.rows();
  }
  // One more held row k: reflect N so that its first column carries k's part in range N,
  // and drop that column.
  void add(const Eigen::Ref<const Vector>& k) {
    const Eigen::Index q = N_.cols();
    if (q == 0) return;
    Vector u = N_.transpose() * k;
    const double norm = u.norm();
    if (norm == 0.0) return;
    u[0] += u[0] >= 0.0 ? norm : -norm;
    const Vector Nu = N_ * u;
    N_.noalias() -= Nu * (u.transpose() * (2.0 / u.squaredNorm()));
    N_ = N_.rightCols(q - 1).eval();
  }
  const Matrix& basis() const { return N_; }

 private:
  Matrix N_;
};

bool holds(double value, double lo, double hi) {
  const double tol = kFeasTol * (1.0 + std::abs(value));
  return value >= lo - tol && value <= hi + tol;
}

// One level's problem in the coordinates d of x + Z d:
//   min sum_j dist(M_j d, [lo_j, hi_j])^2   s.t.   klo <= K d <= khi,
// with d = 0 feasible for K. A row's side says which bound its model targets: -1 lower,
// +1 upper, 0 none (inside its band). Held kept rows are equalities at their bound.
class LevelProblem {
 public:
  LevelProblem(const Matrix& M, const Vector& lo, const Vector& hi, const std::vector<char>& eq,
               const Matrix& K, const Vector& klo, const Vector& khi)
      : M_(M), lo_(lo), hi_(hi), eq_(eq), K_(K), klo_(klo), khi_(khi) {}

  // The cold primal active-set method from d = 0. Returns false at the iteration limit.
  bool solve_cold(int& iterations) {
    const Eigen::Index m = M_.rows(), k = K_.rows();
    d_ = Vector::Zero(M_.cols());
    side_.assign(m, 0);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (eq_[j] || lo_[j] > 0.0) side_[j] = -1;
      else if (hi_[j] < 0.0) side_[j] = +1;
    }
    held_.clear();
    held_side_.assign(k, 0);
    factor_held();
    // start with the kept rows that sit on a bound at d = 0 held (those the level above
    // pushed there), as long as they are independent: a legal working set of a primal
    // active-set method, and usually most of the final one; a wrong one is released below
    for (Eigen::Index i = 0; i < k; ++i) {
      const int8_t s = klo_[i] == 0.0 ? -1 : (khi_[i] == 0.0 ? +1 : 0);
      if (s == 0 || null_.basis().cols() == 0) continue;
      const double inside = (null_.basis().transpose() * K_.row(i).transpose()).norm();
      if (inside <= 1e-9 * K_.row(i).norm()) continue;
      null_.add(K_.row(i).transpose());
      held_side_[i] = s;
      held_.push_back(static_cast<int>(i));
    }
    const int limit = 10 * static_cast<int>(m + k) + 50;
    bool at_minimiser = false;  // a full step with no breakpoint lands on the model's minimiser
    for (int it = 0; it < limit; ++it) {
      ++iterations;
      const Vector p = at_minimiser ? Vector::Zero(d_.size()) : step();
      at_minimiser = false;
      if (p.norm() <= 1e-12 * (1.0 + d_.norm())) {
        const int wrong = wrong_multiplier();
        if (wrong >= 0) {
          held_side_[held_[wrong]] = 0;
          held_.erase(held_.begin() + wrong);
          factor_held();
          continue;
        }
        // the working set's own point when it passes (the one a warm start computes, so
        // that both give the same bits); else the iterate, optimal by construction
        const Vector iterate = d_;
        if (!settle() || !optimal()) d_ = iterate;
        return true;
      }
      const int blocked = advance(p);
      if (blocked == 1) null_.add(K_.row(held_.back()).transpose());
      at_minimiser = blocked == 0;
    }
    return false;
  }

  // The remembered working set tried directly: true when its point is optimal.
  bool solve_warm(const std::vector<int8_t>& side, const std::vector<int>& held,
                  const std::vector<int8_t>& held_side) {
    const Eigen::Index m = M_.rows(), k = K_.rows();
    side_ = side;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (eq_[j]) side_[j] = -1;
      else if ((side_[j] < 0 && !std::isfinite(lo_[j])) || (side_[j] > 0 && !std::isfinite(hi_[j])))
        return false;
    }
    held_ = held;
    held_side_.assign(k, 0);
    for (size_t i = 0; i < held.size(); ++i) {
      const int8_t s = held_side[i];
      if ((s < 0 && !std::isfinite(klo_[held[i]])) || (s > 0 && !std::isfinite(khi_[held[i]])))
        return false;
      held_side_[held[i]] = s;
    }
    return settle() && optimal();
  }

  const Vector& d() const { return d_; }
  const std::vector<int8_t>& side() const { return side_; }
  const std::vector<int>& held() const { return held_; }
  int8_t held_side(int i) const { return held_side_[i]; }

 private:
  // The point of the working set, computed from it alone (so that the same working set
  // gives the same bits, however it was found): the least-norm point on the held rows'
  // bounds, then the targeted rows' least squares in the held rows' null space. False
  // when the held rows are not independent.
  bool settle() {
    std::sort(held_.begin(), held_.end());
    if (!factor_held()) return false;
    d_ = lstsq(held_rows(), held_bounds());
    d_ += step();
    return true;
  }

  // The optimality conditions at d: every row on the side its model says, every kept row
  // met, no held row with a multiplier of the wrong sign.
  bool optimal() const {
    const Eigen::Index m = M_.rows(), k = K_.rows();
    const Vector y = M_ * d_;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (eq_[j]) continue;
      const double tol = kFeasTol * (1.0 + std::abs(y[j]));
      if (side_[j] < 0 && y[j] > lo_[j] + tol) return false;
      if (side_[j] > 0 && y[j] < hi_[j] - tol) return false;
      if (side_[j] == 0 && !holds(y[j], lo_[j], hi_[j])) return false;
    }
    if (k) {
      const Vector kd = K_ * d_;
      for (Eigen::Index i = 0; i < k; ++i)
        if (!holds(kd[i], klo_[i], khi_[i])) return false;
    }
    return wrong_multiplier() < 0;
  }

  Matrix held_rows() const {
    Matrix Kw(held_.size(), K_.cols());
    for (size_t i = 0; i < held_.size(); ++i) Kw.row(i) = K_.row(held_[i]);
    return Kw;
  }

  bool factor_held() { return null_.compute(held_rows()); }

  Vector held_bounds() const {
    Vector b(held_.size());
    for (size_t i = 0; i < held_.size(); ++i)
      b[i] = held_side_[held_[i]] < 0 ? klo_[held_[i]] : khi_[held_[i]];
    return b;
  }

  // The targeted rows as a least-squares system: (M_T, t_T).
  void targeted(Matrix& MT, Vector& t) const {
    int count = 0;
    for (int8_t s : side_) count += s != 0;
    MT.resize(count, M_.cols());
    t.resize(count);
    int i = 0;
    for (Eigen::Index j = 0; j < M_.rows(); ++j) {
      if (side_[j] == 0) continue;
      MT.row(i) = M_.row(j);
      t[i++] = side_[j] < 0 ? lo_[j] : hi_[j];
    }
  }

  // The step p to the minimiser of the current model with the held rows fixed (least norm).
  Vector step() const {
    Matrix MT;
    Vector t;
    targeted(MT, t);
    if (MT.rows() == 0) return Vector::Zero(M_.cols());
    if (held_.empty()) return lstsq(MT, t - MT * d_);
    const Matrix& N = null_.basis();
    if (N.cols() == 0) return Vector::Zero(M_.cols());
    return N * lstsq(MT * N, t - MT * d_);
  }

  // At the model's minimiser: the held row whose multiplier has the wrong sign (the
  // largest), or -1. Stationarity: M_T^T (M_T d - t) + K_W^T lambda = 0; a row held at its
  // upper bound needs lambda >= 0, at its lower bound lambda <= 0.
  int wrong_multiplier() const {
    if (held_.empty()) return -1;
    Matrix MT;
    Vector t;
    targeted(MT, t);
    const Vector g = MT.transpose() * (MT * d_ - t);
    const Vector lambda = lstsq(held_rows().transpose(), -g);
    // relative to the level's own gradient: rows weighted small (7.14) have small
    // multipliers, and an absolute floor would accept a wrong sign on them
    const double tol =
        1e-9 * std::max(lambda.lpNorm<Eigen::Infinity>(), g.lpNorm<Eigen::Infinity>());
    int worst = -1;
    double worst_value = tol;
    for (size_t i = 0; i < held_.size(); ++i) {
      const double wrong = -held_side_[held_[i]] * lambda[i];
      if (wrong > worst_value) {
        worst_value = wrong;
        worst = static_cast<int>(i);
      }
    }
    return worst;
  }

  // Move along p to the first breakpoint: a kept row reaching a bound (held from then on),
  // a free row leaving its band (targeted), a targeted row entering its band (freed).
  // Returns 1 when a kept row was held (the held rows' factor is then out of date), 2 when
  // a level row changed side, 0 when the full step was taken.
  int advance(const Vector& p) {
    double alpha = 1.0;
    int kind = 0, index = -1;  // kind 1: kept row, 2: level row
    int8_t new_side = 0;
    const double pn = p.norm();
    if (K_.rows()) {
      const Vector kp = K_ * p, kd = K_ * d_;
      for (Eigen::Index i = 0; i < K_.rows(); ++i) {
        if (held_side_[i] != 0) continue;
        // a row that the step barely moves is not held: it would make the held rows
        // numerically dependent
        const double eps = 1e-10 * K_.row(i).norm() * pn;
        double a = kInf;
        int8_t s = 0;
        if (kp[i] > eps && std::isfinite(khi_[i])) a = (khi_[i] - kd[i]) / kp[i], s = +1;
        else if (kp[i] < -eps && std::isfinite(klo_[i])) a = (klo_[i] - kd[i]) / kp[i], s = -1;
        a = std::max(a, 0.0);
        if (a < alpha) alpha = a, kind = 1, index = static_cast<int>(i), new_side = s;
      }
    }
    const Vector mp = M_ * p, md = M_ * d_;
    for (Eigen::Index j = 0; j < M_.rows(); ++j) {
      if (eq_[j]) continue;
      const double eps = 1e-13 * (1.0 + M_.row(j).norm() * pn);
      double a = kInf;
      int8_t s = 0;
      if (side_[j] == 0) {
        if (mp[j] > eps && std::isfinite(hi_[j])) a = (hi_[j] - md[j]) / mp[j], s = +1;
        else if (mp[j] < -eps && std::isfinite(lo_[j])) a = (lo_[j] - md[j]) / mp[j], s = -1;
      } else if (side_[j] < 0 && mp[j] > eps) {
        a = (lo_[j] - md[j]) / mp[j];
      } else if (side_[j] > 0 && mp[j] < -eps) {
        a = (hi_[j] - md[j]) / mp[j];
      }
      a = std::max(a, 0.0);
      if (a < alpha) alpha = a, kind = 2, index = static_cast<int>(j), new_side = s;
    }
    d_ += alpha * p;
    if (kind == 1) {
      held_side_[index] = new_side;
      held_.push_back(index);
    } else if (kind == 2) {
      side_[index] = new_side;
    }
    return kind;
  }

  const Matrix& M_;
  const Vector& lo_;
  const Vector& hi_;
  const std::vector<char>& eq_;
  const Matrix& K_;
  const Vector& klo_;
  const Vector& khi_;
  Vector d_;
  std::vector<int8_t> side_;
  std::vector<int> held_;          // local indices of held kept rows
  std::vector<int8_t> held_side_;  // per kept row
  HeldNullSpace null_;
};

}  // namespace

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
  Matrix CZ;
  if (kept_.count) {
    CZ = kept_.C.topRows(kept_.count) * Z_;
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
    if (warm_start && memory.valid && static_cast<Eigen::Index>(memory.side.size()) == m) {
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
      kept_.lower[at] = lower[j];
      kept_.upper[at] = upper[j];
      kept_.id[at] = first_row + static_cast<int>(j);
    }
  }
  if (!frozen.empty()) {
    Matrix F(frozen.size(), r);
    for (size_t i = 0; i < frozen.size(); ++i) F.row(i) = M.row(frozen[i]);
    Z_ = Z_ * null_basis(F);
  }
  return Status::kOptimal;
}

}  // namespace forcectl
