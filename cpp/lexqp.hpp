// The strict hierarchical least-squares solver behind the `hqp` backend.
//
// Semantics (those of `hqp-proxsuite`, the product's reference): level i minimises the
// squared norm of its rows' violations of lower <= A x <= upper, in row units (rows are
// not normalised, so row weights inside a level count, thesis eq. 7.14), over the points
// optimal for every level above it; among the points optimal for every level, the one of
// least ||x||.
//
// Method: the classic one of the dedicated HQP solvers (thesis §3.3). Each level is solved
// in the null space Z of the rows frozen so far, x + Z d, by a primal active-set method on
// the piecewise-quadratic objective sum_j dist(a_j (x + Z d), [l_j, u_j])^2 under the
// inequalities kept from the levels above. Rows with non-zero slack and equality rows are
// then frozen (3.14), rows met with zero slack are kept as inequalities (3.15). The last
// step is one more level, x itself with target 0: the least-norm tie-break.
//
// Warm start: each level remembers its final working set (which rows were targeted at
// which bound, which kept rows were held). The next solve of a problem of the same shape
// first tries that working set: one equality-constrained least-squares solve, accepted only
// if it passes the optimality conditions; otherwise the cold active-set method runs. The
// answer is therefore the same either way; only the time differs.
#pragma once

#include <cstdint>
#include <vector>

#include "linalg.hpp"

namespace forcectl {

enum class Status : int { kOptimal = 0, kIterationLimit = 1, kNonFinite = 2 };

// Counters of one solve (reset by every call of LexQP::solve).
struct SolveCounters {
  int iterations = 0;     // active-set iterations, all levels
  int warm_accepted = 0;  // levels whose remembered working set was optimal again
  int warm_rejected = 0;  // levels that tried one and fell back to the cold method
  int levels_solved = 0;  // levels that needed a solve (not met at the current point)
};

// The final working set of one level, as the warm start of the next solve.
struct LevelMemory {
  std::vector<int8_t> side;                   // per row: -1 at lower, +1 at upper, 0 free
  std::vector<std::pair<int, int8_t>> held;   // kept rows held (global row, side)
  bool valid = false;
  // Back-off when the problems change faster than the working sets (a bench of unrelated
  // stacks, a jump of the reference): after two rejections in a row, the next 2^(misses-1)
  // solves (at most 32) go straight to the cold method. A choice of method, never of answer.
  int misses = 0;
  int skip = 0;
};

class LexQP {
 public:
  static constexpr double kRankRtol = forcectl::kRankRtol;  // the rank rule (linalg.hpp)

  // A: all rows of all levels, stacked (m x n); ends[i]: one past the last row of level i.
  // x: output (n). Returns the status; counters() tells what the solve did.
  Status solve(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
               const Eigen::Ref<const Vector>& upper, const std::vector<int>& ends,
               Eigen::Ref<Vector> x);

  const SolveCounters& counters() const { return counters_; }

  // Each level's violation norm at x, in row units (HierarchicalProblem.residuals):
  // sqrt(sum over its rows of dist(a_j x, [l_j, u_j])^2), into out (one per level).
  static void residuals(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
                        const Eigen::Ref<const Vector>& upper, const std::vector<int>& ends,
                        const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> out);
  void forget() { memory_.clear(); }
  bool warm_start = true;

 private:
  struct Kept {
    RowMatrix C;           // full-space rows (capacity m)
    Matrix CZ;             // the same rows in the coordinates of the current Z
    Vector lower, upper;
    std::vector<int> id;   // global row index
    int count = 0;
  };

  bool same_shape(int n, const std::vector<int>& ends) const;
  Status level(const Eigen::Ref<const RowMatrix>& A, const Eigen::Ref<const Vector>& lower,
               const Eigen::Ref<const Vector>& upper, int first_row, LevelMemory& memory,
               bool least_norm);

  SolveCounters counters_;
  std::vector<LevelMemory> memory_;
  std::vector<int> memory_ends_;
  int memory_n_ = -1;
  // per-solve state
  Vector x_;
  Matrix Z_;
  Kept kept_;
};

}  // namespace forcectl
