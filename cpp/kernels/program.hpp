// A phase's compiled constraints as one program: each entry writes one constraint's rows
// (rows.hpp, clik.hpp) at its place in the stacked block, from the cycle's inputs, set
// once a cycle by group (joints, path, tool, normal, joint target). One call then writes
// them all, where a call per constraint from Python cost 3–12 µs each.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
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

  struct Entry {
    Kind kind;
    Eigen::Index row;   // its first row in the block
    Eigen::Index rows;  // how many
    double p[5];        // its parameters
    Indices index;      // the CLIK's task rows
  };

  void add(Kind kind, Eigen::Index row, Eigen::Index rows, const double* params, int count,
           const Indices& index = Indices()) {
    Entry e{kind, row, rows, {0, 0, 0, 0, 0}, index};
    for (int i = 0; i < count; ++i) e.p[i] = params[i];
    entries_.push_back(std::move(e));
  }

  Inputs& inputs() { return in_; }
  Eigen::Index size() const { return static_cast<Eigen::Index>(entries_.size()); }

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
          tracking_rows(in_.Ts, e.p[0], e.p[1], 0, in_.q, in_.qd, in_.q_ref, in_.qd_ref, Ae, le,
                        he);
          break;
        case Kind::kPathTracking: {
          need(in_.has_path, "the path");
          shape(e.rows == 2 && A.cols() > n, "path_tracking");
          using One = Eigen::Matrix<double, 1, 1>;  // s as a coordinate of its own
          const One s(in_.s), sd(in_.sd), s_ref(in_.s_ref), sd_ref(in_.sd_ref);
          tracking_rows(in_.Ts, e.p[0], e.p[1], n, s, sd, s_ref, sd_ref, Ae, le, he);
          break;
        }
        case Kind::kPathLimits:
          need(in_.has_path, "the path");
          shape(e.rows == 1 && A.cols() > n, "path_limits");
          path_limit_rows(in_.Ts, in_.sd, e.p[0], e.p[1], n, Ae, le, he);
          break;
        case Kind::kForce:
          need(in_.has_normal, "the surface normal");
          shape(e.rows == 1 && in_.J_n.size() == n && A.cols() >= n, "force");
          force_rows(e.p[0], e.p[1], e.p[2], e.p[3], e.p[4], in_.J_n, in_.normal_bias, in_.qd,
                     in_.force, Ae, le, he);
          break;
        case Kind::kClik: {
          need(in_.has_path && in_.has_tool, "the path and the tool");
          shape(e.rows == e.index.size() && in_.J.cols() == n && A.cols() == n + 1, "clik");
          const StridedMatrix J(in_.J);
          clik_rows({J, in_.bias, in_.x, in_.xd}, PathPoint{in_.g, in_.G, in_.dG, in_.sd},
                    in_.phi_ref, e.p[0], e.p[1], e.p[2], e.index, Ae, le);
          he = le;
          break;
        }
      }
    }
  }

 private:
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
