// Dense linear algebra of the strict solver (lexqp.hpp): the types, the rank rule, the null
// basis of frozen rows and the active-set step's least squares.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace forcectl {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// Rank decisions: a pivot below kRankRtol * max(1, largest pivot) counts as zero (the same
// rule as forcectl.solvers.linalg.RANK_RTOL).
constexpr double kRankRtol = 1e-9;

namespace detail {

using QR = Eigen::ColPivHouseholderQR<Matrix>;

// Numerical rank of a pivoted QR: pivots above kRankRtol * max(1, largest pivot).
inline int numeric_rank(const QR& qr) {
  const Matrix& R = qr.matrixQR();
  const Eigen::Index p = std::min(R.rows(), R.cols());
  if (p == 0) return 0;
  const double tol = kRankRtol * std::max(1.0, std::abs(R(0, 0)));
  int rank = 0;
  while (rank < p && std::abs(R(rank, rank)) > tol) ++rank;
  return rank;
}

// Orthonormal basis (columns) of null(M), M of r columns: from a pivoted QR of M^T.
inline Matrix null_basis(const Matrix& M) {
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
      if (k == 0) tol = kRankRtol * std::max(1.0, std::abs(beta));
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

}  // namespace detail
}  // namespace forcectl
