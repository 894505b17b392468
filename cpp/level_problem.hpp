// One level's primal active-set method, in the null space of the rows frozen above it
// (lexqp.hpp).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "held_factor.hpp"
#include "linalg.hpp"

namespace forcectl::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFeasTol = 1e-9;  // a row within 1e-9 (1 + |value|) of its band holds

inline bool holds(double value, double lo, double hi) {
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

}  // namespace forcectl::detail
