// The held rows' factorisation of one level's active-set method (lexqp.hpp), updated as
// rows are held and released.
#pragma once

#include "linalg.hpp"

namespace forcectl::detail {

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
      if (part == 0.0 || part <= kRankRtol * Kw.row(i).norm()) return false;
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
  bool add(const Eigen::Ref<const Vector>& k, double rtol = kRankRtol) {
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

}  // namespace forcectl::detail
