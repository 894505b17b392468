// The robot's kinematics in one call: every joint's placement, the tools' world poses,
// their world-aligned geometric Jacobians (5.2) and J̇ q̇, the classical acceleration of the
// tool point with q̈ = 0 (what Pinocchio's forwardKinematics(q, q̇, 0),
// computeJointJacobians and getFrameClassicalAcceleration(LOCAL_WORLD_ALIGNED) give, for a
// tree of revolute and prismatic joints, read from Pinocchio's reduced model once).
#pragma once

#include <Eigen/Dense>
#include <utility>
#include <vector>

#include "types.hpp"

namespace forcectl::kernels {

// One joint of the tree: its parent (-1: the world), its placement in the parent joint's
// frame, its axis in its own frame, revolute or prismatic, and its place in q.
struct ChainJoint {
  int parent;
  Mat3 R;
  Vec3 p;
  Vec3 axis;
  bool revolute;
  int column;
};

// A tool frame fixed on a joint: its placement in that joint's frame.
struct ChainTool {
  int joint;
  Mat3 R;
  Vec3 p;
};

// Per tool, in the output row (row-major): position (3), rotation (9), J (6 × n), J̇ q̇ (6).
inline Eigen::Index tool_block(Eigen::Index n) { return 3 + 9 + 6 * n + 6; }

class Chain {
 public:
  Chain(std::vector<ChainJoint> joints, std::vector<ChainTool> tools, int n)
      : joints_(std::move(joints)), tools_(std::move(tools)), n_(n), state_(joints_.size()) {}

  Eigen::Index n() const { return n_; }
  Eigen::Index size() const { return static_cast<Eigen::Index>(tools_.size()) * tool_block(n_); }

  // q, q̇ in the robot file's order; out: size() doubles.
  void update(const VectorIn& q, const VectorIn& qd, Eigen::Ref<Eigen::VectorXd> out) {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const ChainJoint& joint = joints_[j];
      const State* parent = joint.parent < 0 ? nullptr : &state_[joint.parent];
      const Mat3 R_p = parent ? parent->R : Mat3::Identity();
      const Vec3 p_p = parent ? parent->p : Vec3::Zero();
      const Vec3 w_p = parent ? parent->w : Vec3::Zero();
      const Vec3 alpha_p = parent ? parent->alpha : Vec3::Zero();
      const Vec3 a_p = parent ? parent->a : Vec3::Zero();
      const double qj = q[joint.column], qdj = qd[joint.column];
      State& s = state_[j];
      const Mat3 R_place = R_p * joint.R;
      s.z = R_place * joint.axis;  // the axis in the world (the joint's motion keeps it)
      Vec3 r = R_p * joint.p;      // from the parent's origin to this joint's
      if (joint.revolute) {
        s.R = R_place * Eigen::AngleAxisd(qj, joint.axis).toRotationMatrix();
        s.w = w_p + s.z * qdj;
        s.alpha = alpha_p + w_p.cross(s.z * qdj);
      } else {
        s.R = R_place;
        r += s.z * qj;
        s.w = w_p;
        s.alpha = alpha_p;
      }
      s.p = p_p + r;
      s.a = a_p + alpha_p.cross(r) + w_p.cross(w_p.cross(r));
      if (!joint.revolute) {
        s.a += 2.0 * w_p.cross(s.z * qdj);
      }
    }
    const Eigen::Index block = tool_block(n_);
    for (std::size_t t = 0; t < tools_.size(); ++t) {
      const ChainTool& tool = tools_[t];
      const State& s = state_[tool.joint];
      double* at = out.data() + static_cast<Eigen::Index>(t) * block;
      const Vec3 r = s.R * tool.p;
      const Vec3 p = s.p + r;
      Eigen::Map<Vec3> position(at);
      Eigen::Map<RowMatrix3> rotation(at + 3);
      position = p;
      rotation = s.R * tool.R;
      Eigen::Map<Jacobian> J(at + 12, 6, n_);
      J.setZero();
      for (int j = tool.joint; j >= 0; j = joints_[j].parent) {  // the tool's support
        const State& sj = state_[j];
        if (joints_[j].revolute) {
          J.col(joints_[j].column) << sj.z.cross(p - sj.p), sj.z;
        } else {
          J.col(joints_[j].column) << sj.z, Vec3::Zero();
        }
      }
      Eigen::Map<Vec6> bias(at + 12 + 6 * n_);
      bias << s.a + s.alpha.cross(r) + s.w.cross(s.w.cross(r)), s.alpha;
    }
  }

 private:
  // A joint's frame in the world: rotation, origin, its axis, the angular velocity, and
  // with q̈ = 0 the angular and the origin's classical acceleration.
  struct State {
    Mat3 R;
    Vec3 p, z, w, alpha, a;
  };
  std::vector<ChainJoint> joints_;
  std::vector<ChainTool> tools_;
  Eigen::Index n_;
  std::vector<State> state_;
};

}  // namespace forcectl::kernels
