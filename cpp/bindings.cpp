// Python bindings of the strict hierarchical solver (module forcectl.solvers._lexqp).
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <limits>
#include <optional>

#include "lexqp.hpp"

namespace nb = nanobind;
using forcectl::LexQP;
using forcectl::RowMatrix;
using forcectl::Vector;

namespace {

// Level ends as LexQP needs them: non-decreasing, the last at A's last row.
void check_ends(const std::vector<int>& ends, Eigen::Index rows) {
  int previous = 0;
  for (int end : ends) {
    if (end < previous || end > rows)
      throw nb::value_error("level ends must be non-decreasing and within A's rows");
    previous = end;
  }
  if (previous != rows) throw nb::value_error("the last level must end at A's last row");
}

}  // namespace

NB_MODULE(_lexqp, m) {
  m.doc() = "The compiled core of the `hqp` backend: a strict hierarchical least-squares "
            "solver (dense primal active set per level, in shrinking null spaces).";
  m.attr("RANK_RTOL") = LexQP::kRankRtol;
  nb::class_<LexQP>(m, "LexQP")
      .def(nb::init<>())
      .def_rw("warm_start", &LexQP::warm_start,
              "Try each level's last working set first (never changes the answer).")
      .def(
          "solve",
          [](LexQP& self, Eigen::Ref<const RowMatrix> A, Eigen::Ref<const Vector> lower,
             Eigen::Ref<const Vector> upper, const std::vector<int>& ends, Eigen::Ref<Vector> x,
             std::optional<Eigen::Ref<Vector>> residuals) {
            const auto n = A.cols(), rows = A.rows();
            if (lower.size() != rows || upper.size() != rows || x.size() != n)
              throw nb::value_error("lower, upper must have A's rows and x A's columns");
            if (residuals && residuals->size() != static_cast<Eigen::Index>(ends.size()))
              throw nb::value_error("residuals must have one value per level");
            check_ends(ends, rows);
            const int status = static_cast<int>(self.solve(A, lower, upper, ends, x));
            if (residuals && status == 0) LexQP::residuals(A, lower, upper, ends, x, *residuals);
            const auto& c = self.counters();
            return nb::make_tuple(status, c.levels_solved, c.iterations, c.warm_accepted,
                                  c.warm_rejected);
          },
          nb::arg("A"), nb::arg("lower"), nb::arg("upper"), nb::arg("ends"), nb::arg("x"),
          nb::arg("residuals").none() = nb::none(),
          "Solve into x (and, when optimal, each level's residual into residuals: the "
          "same as the static residuals). Returns (status, levels solved, active-set "
          "iterations, warm starts accepted, warm starts rejected); status 0 optimal, 1 "
          "iteration limit, 2 non-finite.")
      .def("forget", &LexQP::forget, "Drop the remembered working sets.")
      .def_static(
          "residuals",
          [](Eigen::Ref<const RowMatrix> A, Eigen::Ref<const Vector> lower,
             Eigen::Ref<const Vector> upper, const std::vector<int>& ends,
             Eigen::Ref<const Vector> x, Eigen::Ref<Vector> out) {
            const auto rows = A.rows();
            if (lower.size() != rows || upper.size() != rows || x.size() != A.cols() ||
                out.size() != static_cast<Eigen::Index>(ends.size()))
              throw nb::value_error("residuals: shapes of A, lower, upper, x, out disagree");
            check_ends(ends, rows);
            LexQP::residuals(A, lower, upper, ends, x, out);
          },
          nb::arg("A"), nb::arg("lower"), nb::arg("upper"), nb::arg("ends"), nb::arg("x"),
          nb::arg("out"),
          "Each level's violation norm at x, in row units, into out (one per level).");
}
