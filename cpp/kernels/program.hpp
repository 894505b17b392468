// A phase's compiled constraints as one program: each entry writes one constraint's rows
// (rows.hpp, clik.hpp) at its place in the stacked block, from the cycle's inputs, set
// once a cycle by group (joints, path, tool, normal, joint target). One call then writes
// them all, instead of a call per constraint from Python.
//
// An entry holds its constraint's parameters by reference: the TrackingParams,
// ForceParams, PathLimitsParams or ClikParams that the Python constraint owns (the binding
// keeps it alive as long as the program). Each run reads their fields then, so a value
// changed between two cycles is in the next cycle's rows. What sets an entry's place and
// size (its row, n, the CLIK's task rows) is fixed when the entry is added.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "clik.hpp"
#include "rows.hpp"

namespace forcectl::kernels {

struct Inputs {
  double Ts = 0.0;
  Eigen::VectorXd q, qd, q_lower, q_upper, qd_max, qdd_max;  // the active joints
  bool has_joints = false;
  Vec3 g, G, dG, phi_ref;  // the path point (4.49–4.51) and the orientation to hold
  double s = 0.0, sd = 0.0, s_ref = 0.0, sd_ref = 0.0;
  bool has_path = false;
  Jacobian J;  // the tool state in the path's frame (tool_state.hpp)
  Vec6 bias, x, xd;
  bool has_tool = false;
  Eigen::VectorXd J_n;  // the normal's row J_Δ, J̇_Δ q̇ and the force f (4.7)
  double normal_bias = 0.0, force = 0.0;
  bool has_normal = false;
  Eigen::VectorXd q_ref, qd_ref;  // the joint planner's next state
  bool has_target = false;
};

class RowProgram {
 public:
  enum class Kind {
    kJointLimits, kClik, kForce, kPathTracking, kJointTracking, kPathLimits, kVelocity
  };

  using Params = std::variant<std::monostate, const TrackingParams*, const ForceParams*,
                              const PathLimitsParams*, const ClikParams*>;

  struct Entry {
    Kind kind;
    Eigen::Index row;   // its first row in the block
    Eigen::Index rows;  // how many
    Params params;      // its constraint's, read every run
    Indices index;      // the CLIK's task rows
  };

  // The entries, each at its first row of the block; the params are read by reference.
  void add_joint_limits(Eigen::Index row, Eigen::Index n) {
    entries_.push_back({Kind::kJointLimits, row, n, {}, {}});
  }
  void add_min_joint_velocity(Eigen::Index row, Eigen::Index n) {
    entries_.push_back({Kind::kVelocity, row, n, {}, {}});
  }
  void add_joint_tracking(Eigen::Index row, Eigen::Index n, const TrackingParams& p) {
    entries_.push_back({Kind::kJointTracking, row, 2 * n, &p, {}});
  }
  void add_path_tracking(Eigen::Index row, const TrackingParams& p) {
    entries_.push_back({Kind::kPathTracking, row, 2, &p, {}});
  }
  void add_path_limits(Eigen::Index row, const PathLimitsParams& p) {
    entries_.push_back({Kind::kPathLimits, row, 1, &p, {}});
  }
  void add_force(Eigen::Index row, const ForceParams& p) {
    entries_.push_back({Kind::kForce, row, 1, &p, {}});
  }
  void add_clik(Eigen::Index row, const Indices& index, const ClikParams& p) {
    for (Eigen::Index i = 0; i < index.size(); ++i)
      if (index[i] < 0 || index[i] >= 6) fail("add_clik: a row is not among 0..5");
    entries_.push_back({Kind::kClik, row, index.size(), &p, index});
  }

  Eigen::Index size() const { return static_cast<Eigen::Index>(entries_.size()); }

  // The cycle's inputs, by group; each throws std::invalid_argument on misshapen arrays.
  void set_joints(double Ts, const VectorIn& q, const VectorIn& qd, const VectorIn& q_lower,
                  const VectorIn& q_upper, const VectorIn& qd_max, const VectorIn& qdd_max) {
    const auto n = q.size();
    if (qd.size() != n || q_lower.size() != n || q_upper.size() != n || qd_max.size() != n ||
        qdd_max.size() != n)
      fail("set_joints: every joint array needs one value per active joint");
    in_.Ts = Ts, in_.q = q, in_.qd = qd, in_.q_lower = q_lower, in_.q_upper = q_upper;
    in_.qd_max = qd_max, in_.qdd_max = qdd_max, in_.has_joints = true;
  }
  void set_path(double s, double sd, double s_ref, double sd_ref, const Vec3In& g,
                const Vec3In& G, const Vec3In& dG, const Vec3In& phi_ref) {
    in_.s = s, in_.sd = sd, in_.s_ref = s_ref, in_.sd_ref = sd_ref;
    in_.g = g, in_.G = G, in_.dG = dG, in_.phi_ref = phi_ref, in_.has_path = true;
  }
  void set_tool(const StridedMatrix& J, const Vec6& bias, const Vec6& x, const Vec6& xd) {
    if (J.rows() != 6) fail("set_tool: J must have 6 rows");
    in_.J = J, in_.bias = bias, in_.x = x, in_.xd = xd, in_.has_tool = true;
  }
  void set_normal(const VectorIn& J_n, double bias, double force) {
    in_.J_n = J_n, in_.normal_bias = bias, in_.force = force, in_.has_normal = true;
  }
  void set_target(const VectorIn& q_ref, const VectorIn& qd_ref) {
    if (q_ref.size() != qd_ref.size()) fail("set_target: q_ref and qd_ref differ in length");
    in_.q_ref = q_ref, in_.qd_ref = qd_ref, in_.has_target = true;
  }

  // Every entry's rows into A (rows x n + paths, its other entries left as they are), lo
  // and hi; throws std::invalid_argument when an entry's inputs are missing or misshapen.
  void run(RowsOut A, BoundsOut lo, BoundsOut hi) const {
    const Eigen::Index n = in_.q.size();
    for (const Entry& e : entries_) {
      if (e.row < 0 || e.row + e.rows > A.rows() || e.row + e.rows > lo.size() ||
          e.row + e.rows > hi.size())
        fail("an entry's rows are outside the block");
      need(in_.has_joints, "the joints");
      auto Ae = A.middleRows(e.row, e.rows);
      auto le = lo.segment(e.row, e.rows);
      auto he = hi.segment(e.row, e.rows);
      switch (e.kind) {
        case Kind::kJointLimits:
          shape(e.rows == n && A.cols() >= n, "joint_limits");
          joint_limit_rows(in_.Ts, in_.q, in_.qd, in_.q_lower, in_.q_upper, in_.qd_max,
                           in_.qdd_max, Ae, le, he);
          break;
        case Kind::kVelocity:
          shape(e.rows == n && A.cols() >= n, "min_joint_velocity");
          velocity_rows(in_.Ts, in_.qd, Ae, le, he);
          break;
        case Kind::kJointTracking:
          need(in_.has_target, "the joint target");
          shape(e.rows == 2 * n && A.cols() >= n && in_.q_ref.size() == n, "joint_reference");
          tracking_rows(in_.Ts, params<TrackingParams>(e), 0, in_.q, in_.qd, in_.q_ref,
                        in_.qd_ref, Ae, le, he);
          break;
        case Kind::kPathTracking: {
          need(in_.has_path, "the path");
          shape(e.rows == 2 && A.cols() > n, "path_tracking");
          using One = Eigen::Matrix<double, 1, 1>;  // s as a coordinate of its own
          const One s(in_.s), sd(in_.sd), s_ref(in_.s_ref), sd_ref(in_.sd_ref);
          tracking_rows(in_.Ts, params<TrackingParams>(e), n, s, sd, s_ref, sd_ref, Ae, le, he);
          break;
        }
        case Kind::kPathLimits:
          need(in_.has_path, "the path");
          shape(e.rows == 1 && A.cols() > n, "path_limits");
          path_limit_rows(in_.Ts, in_.sd, params<PathLimitsParams>(e), n, Ae, le, he);
          break;
        case Kind::kForce:
          need(in_.has_normal, "the surface normal");
          shape(e.rows == 1 && in_.J_n.size() == n && A.cols() >= n, "force");
          force_rows(params<ForceParams>(e), in_.J_n, in_.normal_bias, in_.qd, in_.force, Ae,
                     le, he);
          break;
        case Kind::kClik: {
          need(in_.has_path && in_.has_tool, "the path and the tool");
          shape(e.rows == e.index.size() && in_.J.cols() == n && A.cols() == n + 1, "clik");
          const StridedMatrix J(in_.J);
          clik_rows({J, in_.bias, in_.x, in_.xd}, PathPoint{in_.g, in_.G, in_.dG, in_.sd},
                    in_.phi_ref, params<ClikParams>(e), e.index, Ae, le);
          he = le;
          break;
        }
      }
    }
  }

 private:
  template <class P>
  static const P& params(const Entry& e) {
    return *std::get<const P*>(e.params);  // add_* sets the kind's type
  }
  static void fail(const std::string& what) { throw std::invalid_argument("RowProgram: " + what); }
  static void need(bool set, const char* what) {
    if (!set) fail(std::string("an entry needs ") + what + ", not set this cycle");
  }
  static void shape(bool ok, const char* who) {
    if (!ok) fail(std::string(who) + ": the inputs' or the block's shape does not fit");
  }

  std::vector<Entry> entries_;
  Inputs in_;
};

}  // namespace forcectl::kernels
