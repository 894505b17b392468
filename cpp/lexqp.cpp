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
  Matrix N = Matrix::Zero(r, r - rank);  // Q's last r - rank columns, Q never formed
  N.bottomRows(r - rank).setIdentity();
  qr.householderQ().applyThisOnTheLeft(N);
  return N;
}

// The least-norm minimiser of ||B y - b||, B (t x q), with storage kept between calls (the
// active-set loop calls it every step). Ranks follow numeric_rank's rule: a Householder QR
// with column pivoting, stopped at the first pivot not above kRankRtol * max(1, |R00|).
// - Wide B (t < q, the usual step: fewer targeted rows than free directions) of full row
//   rank: one QR of B^T = Q R (rows of B pivoted), y = Q R^-T (P^T b).
// - Otherwise B P = Q R, of rank k: at full column rank the solution is unique; else the
//   least-norm solution of the trapezoid [R1 R2] z = (Q^T b)_k comes from a QR of its
//   transpose (a complete orthogonal decomposition).
class LeastSquares {
 public:
  // B and b are overwritten; y (q) receives the solution.
  void solve(Eigen::Ref<Matrix> B, Eigen::Ref<Vector> b, Eigen::Ref<Vector> y) {
    const Eigen::Index t = B.rows(), q = B.cols();
    y.setZero();
    if (t == 0 || q == 0) return;
    reserve(std::max(t, q));
    if (t < q) {
      auto Bt = T_.topLeftCorner(q, t);
      Bt = B.transpose();
      if (factor(Bt, nullptr) == t) {
        for (Eigen::Index k = 0; k < t; ++k) z_[k] = b[perm_[k]];
        Bt.topLeftCorner(t, t).triangularView<Eigen::Upper>().transpose().solveInPlace(
            z_.head(t));
        y.head(t) = z_.head(t);
        for (Eigen::Index k = t - 1; k >= 0; --k)
          y.tail(q - k).applyHouseholderOnTheLeft(Bt.col(k).tail(q - k - 1), hcoeffs_[k],
                                                  work_.data());
        return;
      }
    }
    const Eigen::Index rank = factor(B, &b);
    if (rank == 0) return;
    z_.head(rank) = b.head(rank);
    if (rank == q) {
      B.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(z_.head(q));
    } else {
      // T = [R1 R2] (rank x q); T^T = Q2 R2: z = Q2 R2^-T c
      auto T = T_.topLeftCorner(q, rank);
      T = B.topRows(rank).transpose();
      T.triangularView<Eigen::StrictlyUpper>().setZero();
      for (Eigen::Index k = 0; k < rank; ++k) {
        double beta = 0.0;
        auto column = T.col(k).tail(q - k);
        column.makeHouseholderInPlace(hcoeffs2_[k], beta);
        if (k + 1 < rank)
          T.bottomRightCorner(q - k, rank - k - 1)
              .applyHouseholderOnTheLeft(column.tail(q - k - 1), hcoeffs2_[k], work_.data());
        T(k, k) = beta;
      }
      T.topLeftCorner(rank, rank).triangularView<Eigen::Upper>().transpose().solveInPlace(
          z_.head(rank));
      z_.segment(rank, q - rank).setZero();
      for (Eigen::Index k = rank - 1; k >= 0; --k)
        z_.segment(k, q - k).applyHouseholderOnTheLeft(T.col(k).tail(q - k - 1), hcoeffs2_[k],
                                                       work_.data());
    }
    for (Eigen::Index j = 0; j < q; ++j) y[perm_[j]] = z_[j];
  }

 private:
  void reserve(Eigen::Index size) {
    if (z_.size() >= size) return;
    perm_.resize(size);
    norms_.resize(size);
    direct_.resize(size);
    work_.resize(size + 1);
    z_.resize(size);
    hcoeffs_.resize(size);
    hcoeffs2_.resize(size);
    T_.resize(size, size);
  }

  // Householder QR with column pivoting of X in place (R on and above the diagonal, the
  // reflections below, their coefficients in hcoeffs_, the column order in perm_), stopped
  // at the numerical rank, which it returns; the reflections are applied to rhs too.
  template <typename Block>
  Eigen::Index factor(Block&& X, Eigen::Ref<Vector>* rhs) {
    const Eigen::Index t = X.rows(), q = X.cols(), p = std::min(t, q);
    for (Eigen::Index j = 0; j < q; ++j)
      perm_[j] = j, norms_[j] = direct_[j] = X.col(j).squaredNorm();
    double tol = 0.0;
    for (Eigen::Index k = 0; k < p; ++k) {
      Eigen::Index best;
      norms_.segment(k, q - k).maxCoeff(&best);
      best += k;
      if (best != k) {
        X.col(k).swap(X.col(best));
        std::swap(perm_[k], perm_[best]);
        std::swap(norms_[k], norms_[best]);
        std::swap(direct_[k], direct_[best]);
      }
      double beta = 0.0;
      auto column = X.col(k).tail(t - k);
      column.makeHouseholderInPlace(hcoeffs_[k], beta);
      if (k == 0) tol = LexQP::kRankRtol * std::max(1.0, std::abs(beta));
      if (std::abs(beta) <= tol) return k;
      const auto essential = column.tail(t - k - 1);
      if (k + 1 < q)
        X.bottomRightCorner(t - k, q - k - 1)
            .applyHouseholderOnTheLeft(essential, hcoeffs_[k], work_.data());
      if (rhs) rhs->tail(t - k).applyHouseholderOnTheLeft(essential, hcoeffs_[k], work_.data());
      X(k, k) = beta;
      for (Eigen::Index j = k + 1; j < q; ++j) {  // the columns' norms below row k, updated
        norms_[j] -= X(k, j) * X(k, j);             // (computed again after cancellation)
        if (norms_[j] <= 1e-8 * direct_[j])
          norms_[j] = direct_[j] = X.col(j).tail(t - k - 1).squaredNorm();
      }
    }
    return p;
  }

  std::vector<Eigen::Index> perm_;
  Vector norms_, direct_, work_, z_, hcoeffs_, hcoeffs2_;
  Matrix T_;
};

// The held rows K_W (w x r) as an updated factorisation K_W^T = Q [R; 0], Q (r x r)
// orthogonal, R (w x w) upper triangular: Q's last r - w columns are an orthonormal basis
// N of null(K_W). Holding one more row is one Householder reflection of Q's trailing
// columns, O(r (r - w)); releasing one is w Givens rotations, O(r w); the multipliers and
// the least-norm point on the held bounds are triangular solves. Nothing is refactorised
// from scratch while the active set moves. The level's rows M are carried along as M Q, so
// that M N (the step's matrix) is updated by the same reflections and rotations.
class HeldFactor {
 public:
  explicit HeldFactor(const Matrix& M) : M_(M) {}
  void reset(Eigen::Index r) {
    Q_.setIdentity(r, r);
    R_.setZero(r, r);
    MQ_ = M_;
    work_.resize(std::max(r, M_.rows()));
    w_ = 0;
    implicit_ = false;
  }
  // From scratch, the rows of Kw in order; false when they are not numerically independent
  // (add's rule). One Householder QR of Kw^T, O(r w^2), then N and M N formed once: w
  // updates of the whole Q would cost O(r^2 w). The held part of Q stays implicit, as the
  // reflections, for the multipliers and the least-norm point; a later add or remove
  // forms it first.
  bool compute(const Matrix& Kw) {
    const Eigen::Index r = Kw.cols(), w = Kw.rows();
    reset(r);
    if (w == 0) return true;
    if (w > r) return false;
    H_ = Kw.transpose();
    tau_.resize(w);
    for (Eigen::Index i = 0; i < w; ++i) {
      auto column = H_.col(i).tail(r - i);
      const double part = column.norm();
      if (part == 0.0 || part <= LexQP::kRankRtol * Kw.row(i).norm()) return false;
      double beta = 0.0;
      column.makeHouseholderInPlace(tau_[i], beta);
      if (i + 1 < w)
        H_.bottomRightCorner(r - i, w - i - 1)
            .applyHouseholderOnTheLeft(column.tail(r - i - 1), tau_[i], work_.data());
      R_.col(i).head(i) = H_.col(i).head(i);
      R_(i, i) = beta;
    }
    w_ = w;
    auto N = Q_.rightCols(r - w);
    N.setZero();
    N.bottomRows(r - w).setIdentity();
    apply_q(N);
    MQ_.rightCols(r - w).noalias() = M_ * N;
    implicit_ = true;
    return true;
  }
  // Hold row k (appended last); false (and nothing changes) when k's part in range N is
  // not above `rtol` times |k|: it would make the held rows dependent. The rank rule's
  // tolerance by default; a row the active-set step ran into has a part there by
  // construction, and is taken whenever that part is not zero.
  bool add(const Eigen::Ref<const Vector>& k, double rtol = LexQP::kRankRtol) {
    if (implicit_) form_q();
    const Eigen::Index r = Q_.rows(), q = r - w_;
    if (q == 0) return false;
    v_.noalias() = Q_.transpose() * k;
    auto tail = v_.tail(q);
    const double part = tail.norm();
    if (part == 0.0 || part <= rtol * k.norm()) return false;
    double tau = 0.0, beta = 0.0;
    tail.makeHouseholderInPlace(tau, beta);
    Q_.rightCols(q).applyHouseholderOnTheRight(tail.tail(q - 1), tau, work_.data());
    MQ_.rightCols(q).applyHouseholderOnTheRight(tail.tail(q - 1), tau, work_.data());
    R_.col(w_).head(w_) = v_.head(w_);
    R_(w_, w_) = beta;
    ++w_;
    return true;
  }
  // Release held row i (of the order they were held in): its column leaves R, and Givens
  // rotations bring R back to triangular, Q rotated alike.
  void remove(Eigen::Index i) {
    if (implicit_) form_q();
    for (Eigen::Index j = i; j + 1 < w_; ++j) R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    R_.col(w_ - 1).setZero();
    for (Eigen::Index j = i; j + 1 < w_; ++j) {
      Eigen::JacobiRotation<double> G;
      G.makeGivens(R_(j, j), R_(j + 1, j));
      R_.block(0, j, w_, w_ - j).applyOnTheLeft(j, j + 1, G.adjoint());
      Q_.applyOnTheRight(j, j + 1, G);
      MQ_.applyOnTheRight(j, j + 1, G);
      R_(j + 1, j) = 0.0;
    }
    --w_;
  }
  // N: orthonormal basis of null(K_W).
  auto basis() const { return Q_.rightCols(Q_.cols() - w_); }
  // M N, the level's rows in range N.
  auto rows_in_basis() const { return MQ_.rightCols(MQ_.cols() - w_); }
  // The least-squares multipliers of K_W^T lambda = b.
  Vector multipliers(const Vector& b) {
    const auto R = R_.topLeftCorner(w_, w_).triangularView<Eigen::Upper>();
    Vector y;
    if (implicit_) {
      Vector qb = b;  // Q^T b: the reflections in order
      for (Eigen::Index i = 0; i < w_; ++i)
        qb.tail(qb.size() - i)
            .applyHouseholderOnTheLeft(H_.col(i).tail(H_.rows() - i - 1), tau_[i], work_.data());
      y = qb.head(w_);
    } else {
      y = Q_.leftCols(w_).transpose() * b;
    }
    R.solveInPlace(y);
    return y;
  }
  // The least-norm d with K_W d = b.
  Vector least_norm(const Vector& b) {
    const auto R = R_.topLeftCorner(w_, w_).triangularView<Eigen::Upper>();
    Vector y = b;
    R.transpose().solveInPlace(y);
    if (!implicit_) return Q_.leftCols(w_) * y;
    Vector d = Vector::Zero(Q_.rows());
    d.head(w_) = y;
    apply_q(d);
    return d;
  }

 private:
  // X <- Q X, Q = H_0 ... H_{w-1} held as its reflections (after compute).
  template <typename Block>
  void apply_q(Block&& X) {
    for (Eigen::Index i = w_ - 1; i >= 0; --i)
      X.bottomRows(X.rows() - i)
          .applyHouseholderOnTheLeft(H_.col(i).tail(H_.rows() - i - 1), tau_[i], work_.data());
  }
  // Q and M Q in full, from the reflections (before an update).
  void form_q() {
    Q_.setIdentity();
    apply_q(Q_);
    MQ_.noalias() = M_ * Q_;
    implicit_ = false;
  }

  const Matrix& M_;
  Matrix Q_, R_, MQ_;
  Matrix H_;    // after compute: the reflections below the diagonal (R above it)
  Vector tau_;  // and their coefficients
  Vector v_, work_;
  Eigen::Index w_ = 0;
  bool implicit_ = false;  // Q's held columns only as H_, tau_ (after compute)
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
      : M_(M), lo_(lo), hi_(hi), eq_(eq), K_(K), klo_(klo), khi_(khi), null_(M),
        m_norm_(M.rowwise().norm()), k_norm_(K.rowwise().norm()) {}

  // The cold primal active-set method from d = 0. Returns false at the iteration limit.
  bool solve_cold(int& iterations) {
    const Eigen::Index m = M_.rows(), k = K_.rows();
    d_ = Vector::Zero(M_.cols());
    refresh();
    side_.assign(m, 0);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (eq_[j] || lo_[j] > 0.0) side_[j] = -1;
      else if (hi_[j] < 0.0) side_[j] = +1;
    }
    held_.clear();
    held_side_.assign(k, 0);
    null_.reset(M_.cols());
    // start with the kept rows that sit on a bound at d = 0 held (those the level above
    // pushed there), as long as they are independent: a legal working set of a primal
    // active-set method, and usually most of the final one; a wrong one is released below
    for (Eigen::Index i = 0; i < k; ++i) {
      const int8_t s = klo_[i] == 0.0 ? -1 : (khi_[i] == 0.0 ? +1 : 0);
      if (s == 0 || !null_.add(K_.row(i).transpose())) continue;
      held_side_[i] = s;
      held_.push_back(static_cast<int>(i));
    }
    const int limit = 10 * static_cast<int>(m + k) + 50;
    bool at_minimiser = false;  // a full step with no breakpoint lands on the model's minimiser
    for (int it = 0; it < limit; ++it) {
      ++iterations;
      if (at_minimiser) p_.setZero(d_.size());
      const Vector& p = at_minimiser ? p_ : step();
      at_minimiser = false;
      if (p.norm() <= 1e-12 * (1.0 + d_.norm())) {
        const int wrong = wrong_multiplier();
        if (wrong >= 0) {
          held_side_[held_[wrong]] = 0;
          held_.erase(held_.begin() + wrong);
          null_.remove(wrong);
          continue;
        }
        // the working set's own point when it passes (the one a warm start computes, so
        // that both give the same bits); else the iterate, optimal by construction
        const Vector iterate = d_;
        if (!settle() || !optimal()) d_ = iterate;
        return true;
      }
      const int blocked = advance(p);
      if (blocked == 1 && !null_.add(K_.row(held_.back()).transpose(), 0.0)) {
        held_side_[held_.back()] = 0;  // dependent on the held rows: already met by the step
        held_.pop_back();
      }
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
    d_ = null_.least_norm(held_bounds());
    refresh();
    d_ += step();
    refresh();
    return true;
  }

  // The optimality conditions at d: every row on the side its model says, every kept row
  // met, no held row with a multiplier of the wrong sign.
  bool optimal() {
    const Eigen::Index m = M_.rows(), k = K_.rows();
    y_.noalias() = M_ * d_;
    const Vector& y = y_;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (eq_[j]) continue;
      const double tol = kFeasTol * (1.0 + std::abs(y[j]));
      if (side_[j] < 0 && y[j] > lo_[j] + tol) return false;
      if (side_[j] > 0 && y[j] < hi_[j] - tol) return false;
      if (side_[j] == 0 && !holds(y[j], lo_[j], hi_[j])) return false;
    }
    if (k) {
      kd_.noalias() = K_ * d_;
      for (Eigen::Index i = 0; i < k; ++i)
        if (!holds(kd_[i], klo_[i], khi_[i])) return false;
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

  // M d and K d from d (after d is set other than by a step).
  void refresh() {
    md_.noalias() = M_ * d_;
    kd_.noalias() = K_ * d_;
  }

  // The bound row j's model targets (side_[j] != 0).
  double target(Eigen::Index j) const { return side_[j] < 0 ? lo_[j] : hi_[j]; }

  // The step p to the minimiser of the current model with the held rows fixed (least
  // norm): p = N z, z = argmin ||M_T N z - (t_T - M_T d)||; M_T N is a selection of the
  // rows of M N, which the held rows' factor keeps up to date.
  const Vector& step() {
    const auto N = null_.basis();
    const auto MN = null_.rows_in_basis();
    const Eigen::Index m = M_.rows(), r = M_.cols(), q = N.cols();
    p_.setZero(r);
    if (q == 0) return p_;
    if (B_.rows() < m || B_.cols() < r) B_.resize(m, r), c_.resize(m), z_.resize(r);
    Eigen::Index count = 0;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (side_[j] == 0) continue;
      B_.row(count).head(q) = MN.row(j);
      c_[count++] = target(j) - md_[j];
    }
    if (count == 0) return p_;
    ls_.solve(B_.topLeftCorner(count, q), c_.head(count), z_.head(q));
    p_.noalias() = N * z_.head(q);
    return p_;
  }

  // At the model's minimiser: the held row whose multiplier has the wrong sign (the
  // largest), or -1. Stationarity: M_T^T (M_T d - t) + K_W^T lambda = 0; a row held at its
  // upper bound needs lambda >= 0, at its lower bound lambda <= 0.
  int wrong_multiplier() {
    if (held_.empty()) return -1;
    g_.setZero(M_.cols());
    for (Eigen::Index j = 0; j < M_.rows(); ++j)
      if (side_[j] != 0) g_ += (md_[j] - target(j)) * M_.row(j).transpose();
    const Vector lambda = null_.multipliers(-g_);
    const Vector& g = g_;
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
      kp_.noalias() = K_ * p;
      const Vector &kp = kp_, &kd = kd_;
      for (Eigen::Index i = 0; i < K_.rows(); ++i) {
        if (held_side_[i] != 0) continue;
        // a row that the step barely moves is not held: it would make the held rows
        // numerically dependent
        const double eps = 1e-10 * k_norm_[i] * pn;
        double a = kInf;
        int8_t s = 0;
        if (kp[i] > eps && std::isfinite(khi_[i])) a = (khi_[i] - kd[i]) / kp[i], s = +1;
        else if (kp[i] < -eps && std::isfinite(klo_[i])) a = (klo_[i] - kd[i]) / kp[i], s = -1;
        a = std::max(a, 0.0);
        if (a < alpha) alpha = a, kind = 1, index = static_cast<int>(i), new_side = s;
      }
    }
    mp_.noalias() = M_ * p;
    const Vector &mp = mp_, &md = md_;
    for (Eigen::Index j = 0; j < M_.rows(); ++j) {
      if (eq_[j]) continue;
      const double eps = 1e-13 * (1.0 + m_norm_[j] * pn);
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
    md_ += alpha * mp_;  // M d and K d follow d
    if (K_.rows()) kd_ += alpha * kp_;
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
  HeldFactor null_;
  LeastSquares ls_;
  Matrix B_;  // the targeted rows of M N (capacity m x r)
  const Vector m_norm_, k_norm_;             // the rows' norms
  Vector md_, kd_;                           // M d and K d, kept with d
  Vector p_, c_, z_, g_, y_, mp_, kp_;       // workspaces of the active-set loop
};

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
