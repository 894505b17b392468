// Python bindings of the cycle's compiled kernels (module forcectl._kernels): the per-cycle
// arithmetic on 3- to 14-element arrays, where a numpy call's overhead outweighs its work.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <algorithm>

#include "chain.hpp"
#include "clik.hpp"
#include "estimation.hpp"
#include "levels.hpp"
#include "program.hpp"
#include "tool_state.hpp"

namespace nb = nanobind;
namespace k = forcectl::kernels;

namespace {

using Vector = Eigen::VectorXd;
using k::Vec3In;

void check(bool ok, const char* what) {
  if (!ok) throw nb::value_error(what);
}

bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// values as little-endian float64 into buf at offset (CDR_LE, as the layout's header says)
void put_doubles(std::string& buf, std::int64_t offset, const k::StridedVector& values) {
  const bool swap = !little_endian();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    unsigned char bytes[8];
    const double v = values[i];
    std::memcpy(bytes, &v, 8);
    if (swap) std::reverse(bytes, bytes + 8);
    std::memcpy(&buf[offset + 8 * i], bytes, 8);
  }
}

}  // namespace

NB_MODULE(_kernels, m) {
  m.doc() = "Compiled kernels of the control cycle: the tool state in a task frame (5.14-5.15) "
            "and along the surface normal (4.7), the most used constraints' rows as a program "
            "(braking 4.43-4.48, CLIK 4.55-4.56, force 4.16-4.19, tracking 7.14, path limits "
            "4.67-4.70), joint friction (6.11), the observer's damped wrench (6.10) and the "
            "CDR joint state.";
  m.def("rows_valid", &k::rows_valid, nb::arg("A"), nb::arg("lower"), nb::arg("upper"),
        "True for rows every backend takes: matching shapes, lower <= upper, no NaN, no +inf "
        "lower or -inf upper, A finite (the caller names what is wrong).");
  m.def(
      "tool_state",
      [](const Vec3In& p, const k::RowMatrix3& R, const k::StridedMatrix& J,
         const k::Indices& active, const k::Vec6& a, const Vec3In& frame_p,
         const k::RowMatrix3& frame_R,
         const k::StridedVector& qd, Eigen::Ref<k::Vec6> x, Eigen::Ref<k::Vec6> xd,
         Eigen::Ref<k::Jacobian> J_A, Eigen::Ref<k::Vec6> bias,
         Eigen::Ref<k::RowMatrix3> rotation) {
        check(J.rows() == 6, "tool_state: J must have 6 rows");
        check(qd.size() == active.size() && J_A.cols() == active.size(),
              "tool_state: qd and J_A need one value, one column, per active joint");
        for (Eigen::Index i = 0; i < active.size(); ++i)
          check(active[i] >= 0 && active[i] < J.cols(),
                "tool_state: an active joint is not a column of J");
        k::tool_state(p, R, J, active, a, frame_p, frame_R, qd, {x, xd, J_A, bias, rotation});
      },
      nb::arg("p"), nb::arg("R"), nb::arg("J"), nb::arg("active"), nb::arg("a"),
      nb::arg("frame_p"), nb::arg("frame_R"), nb::arg("qd"), nb::arg("x").noconvert(),
      nb::arg("xd").noconvert(), nb::arg("J_A").noconvert(), nb::arg("bias").noconvert(),
      nb::arg("rotation").noconvert(),
      "The tool in the frame into x, xd, J_A, bias, rotation (the caller's arrays: nothing "
      "is allocated a cycle): the columns of J named by active, a = J̇ q̇ (6), qd the "
      "active joints' velocities.");
  m.def(
      "pose_in_frame",
      [](const Vec3In& frame_p, const k::RowMatrix3& frame_R, const Vec3In& p,
         const k::RowMatrix3& R,
         Eigen::Ref<k::Vec3> position, Eigen::Ref<k::Vec3> xzx) {
        const auto [local, R_rel] = k::in_frame(p, R, frame_p, frame_R);
        position = local;
        xzx = k::xzx_from_matrix(R_rel);  // (5.3)
      },
      nb::arg("frame_p"), nb::arg("frame_R"), nb::arg("p"), nb::arg("R"),
      nb::arg("position").noconvert(), nb::arg("xzx").noconvert(),
      "The pose (p, R) in the frame (frame_p, frame_R): its position into position, the XZX "
      "angles of its rotation (theta in [0, pi]) into xzx.");
  m.def(
      "point_between",
      [](const Vec3In& point, const Vec3In& from_p, const k::RowMatrix3& from_R,
         const Vec3In& to_p, const k::RowMatrix3& to_R, Eigen::Ref<k::Vec3> out) {
        out = k::point_in_frame(from_R * point + from_p, to_p, to_R);
      },
      nb::arg("point"), nb::arg("from_p"), nb::arg("from_R"), nb::arg("to_p"), nb::arg("to_R"),
      nb::arg("out").noconvert(),
      "A point given in one frame (from_p, from_R), in another (to_p, to_R), into out.");
  m.def(
      "to_local",
      [](const Vec3In& p, const Vec3In& origin, const k::RowMatrix3& R, Eigen::Ref<k::Vec3> out) {
        out = k::point_in_frame(p, origin, R);
      },
      nb::arg("p"), nb::arg("origin"), nb::arg("R"), nb::arg("out").noconvert(),
      "A world point in the frame (origin, R) (5.5), into out.");
  m.def(
      "plant_step",
      [](Eigen::Ref<Vector> q, Eigen::Ref<Vector> qd, Eigen::Ref<Vector> qdd,
         const Eigen::Ref<const k::Indices>& active, const k::StridedVector& qdd_active,
         double Ts, double half_Ts2) {
        check(qd.size() == q.size() && qdd.size() == q.size() &&
                  qdd_active.size() == active.size(),
              "plant_step: q, qd, qdd must match, and qdd_active the active joints");
        for (Eigen::Index i = 0; i < active.size(); ++i)
          check(active[i] >= 0 && active[i] < q.size(), "plant_step: an active joint is not one");
        qdd.setZero();
        for (Eigen::Index i = 0; i < active.size(); ++i) qdd[active[i]] = qdd_active[i];
        for (Eigen::Index i = 0; i < q.size(); ++i) {  // (2.2), (2.3), as numpy orders them
          const double step = Ts * qd[i];
          q[i] += step + half_Ts2 * qdd[i];
          qd[i] += Ts * qdd[i];
        }
      },
      nb::arg("q").noconvert(), nb::arg("qd").noconvert(), nb::arg("qdd").noconvert(),
      nb::arg("active"), nb::arg("qdd_active"), nb::arg("Ts"), nb::arg("half_Ts2"),
      "One cycle of constant accelerations in place: qdd = qdd_active on the active joints, "
      "0 elsewhere; q += Ts qd + half_Ts2 qdd (2.2); qd += Ts qdd (2.3).");
  m.def(
      "held_contact_torques",
      [](const k::StridedMatrix& J_tool, const k::StridedMatrix& J_holder, const Vec3In& p_tool,
         const Vec3In& p_holder, const Vec3In& f, Eigen::Ref<Vector> out) {
        check(J_tool.rows() == 6 && J_holder.rows() == 6 && J_tool.cols() == J_holder.cols() &&
                  out.size() == J_tool.cols(),
              "held_contact_torques: J_tool and J_holder must be 6 x n and out n long");
        // tau_ext = J_c^T f with J_c = J_t,lin - (J_h,lin - [r]x J_h,ang), r = p_t - p_h
        // (the tool point's velocity relative to the surface point it touches, 6.1):
        // J_t,lin^T f - J_h,lin^T f - J_h,ang^T (r x f), without forming J_c
        const k::Vec3 moment = (p_tool - p_holder).cross(f);
        out = J_tool.topRows<3>().transpose() * f - J_holder.topRows<3>().transpose() * f -
              J_holder.bottomRows<3>().transpose() * moment;
      },
      nb::arg("J_tool"), nb::arg("J_holder"), nb::arg("p_tool"), nb::arg("p_holder"),
      nb::arg("f"), nb::arg("out").noconvert(),
      "The joint torques of a force f on the tool at p_tool and of -f on the holding arm's "
      "body at the same point (its frame at p_holder), into out.");
  m.def(
      "normal_kinematics",
      [](const Vec3In& p, const Vec3In& n, const Vec3In& surface_p, const k::StridedMatrix& J,
         const k::Indices& active, const k::Vec6& a, Eigen::Ref<Eigen::VectorXd> J_n) {
        check(J.rows() == 6 && J_n.size() == active.size(),
              "normal_kinematics: J must have 6 rows and J_n one value per active joint");
        for (Eigen::Index i = 0; i < active.size(); ++i)
          check(active[i] >= 0 && active[i] < J.cols(),
                "normal_kinematics: an active joint is not a column of J");
        const auto [depth, bias] = k::normal_kinematics(p, n, surface_p, J, active, a, J_n);
        return nb::make_tuple(depth, bias);
      },
      nb::arg("p"), nb::arg("n"), nb::arg("surface_p"), nb::arg("J"), nb::arg("active"),
      nb::arg("a"), nb::arg("J_n").noconvert(),
      "(depth, J̇_Δ q̇) of the tool point p along the normal n, and J_Δ into J_n.");
  m.def(
      "friction_torque",
      [](const k::StridedVector& qd, nb::DRef<const Eigen::MatrixXd> theta, double band,
         k::BoundsOut out) {
        check(theta.rows() == qd.size() && theta.cols() == 4 && out.size() == qd.size(),
              "friction_torque: theta must be joints x 4 and out one value per joint");
        check(band > 0.0, "friction_torque: band must be > 0");
        for (Eigen::Index i = 0; i < qd.size(); ++i) {
          const double row[4] = {theta(i, 0), theta(i, 1), theta(i, 2), theta(i, 3)};
          out[i] = k::friction_torque(qd[i], row, band);
        }
      },
      nb::arg("qd"), nb::arg("theta"), nb::arg("band"), nb::arg("out").noconvert(),
      "fr(qd) per joint (6.11) into out; theta's rows (d_p, tc_p, d_n, tc_n).");
  m.def(
      "external_wrench",
      [](nb::DRef<const Eigen::MatrixXd> J, const k::StridedVector& r, double sigma_min,
         k::BoundsOut f) {
        check(r.size() == J.cols() && f.size() == J.rows(),
              "external_wrench: r needs one value a column of J, f one a row");
        k::external_wrench(J, r, sigma_min, f);
      },
      nb::arg("J"), nb::arg("r"), nb::arg("sigma_min"), nb::arg("f").noconvert(),
      "The damped least-squares f with J^T f = r (6.10) into f.");
  m.def(
      "joint_state_cdr",
      [](nb::bytes layout, std::int32_t sec, std::uint32_t nanosec, std::int64_t position_at,
         const k::StridedVector& position, std::int64_t velocity_at,
         const k::StridedVector& velocity, std::int64_t effort_at,
         std::optional<k::StridedVector> effort) {
        std::string buf(layout.c_str(), layout.size());
        const auto fits = [&](std::int64_t at, Eigen::Index n) {
          const auto end = at + 8 * static_cast<std::int64_t>(n);
          return at >= 0 && end <= static_cast<std::int64_t>(buf.size());
        };
        check(buf.size() >= 12 && fits(position_at, position.size()) &&
                  fits(velocity_at, velocity.size()) &&
                  (!effort || fits(effort_at, effort->size())),
              "joint_state_cdr: an array does not fit the layout");
        unsigned char stamp[8];
        for (int b = 0; b < 4; ++b) {
          stamp[b] = static_cast<unsigned char>(static_cast<std::uint32_t>(sec) >> (8 * b));
          stamp[4 + b] = static_cast<unsigned char>(nanosec >> (8 * b));
        }
        std::memcpy(&buf[4], stamp, 8);  // the header's stamp, after the encapsulation
        put_doubles(buf, position_at, position);
        put_doubles(buf, velocity_at, velocity);
        if (effort) put_doubles(buf, effort_at, *effort);
        return nb::bytes(buf.data(), buf.size());
      },
      nb::arg("layout"), nb::arg("sec"), nb::arg("nanosec"), nb::arg("position_at"),
      nb::arg("position"), nb::arg("velocity_at"), nb::arg("velocity"), nb::arg("effort_at"),
      nb::arg("effort").none(),
      "A CDR sensor_msgs/msg/JointState: the layout's bytes with the stamp and the three "
      "arrays' doubles written at their offsets (effort None: left as the layout has it).");
  using Placements = nb::ndarray<const double, nb::shape<-1, 3, 3>, nb::c_contig, nb::device::cpu>;
  using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
  nb::class_<k::Chain>(m, "Chain",
                       "The robot's joint tree: update writes the tools' poses, Jacobians "
                       "and J̇ q̇ (5.2) for one (q, q̇).")
      .def("__init__", [](k::Chain* self, const k::Indices& parents, Placements R,
                          Points p, Points axes, const k::Indices& revolute,
                          const k::Indices& columns, const k::Indices& tool_joints,
                          Placements tool_R, Points tool_p, Eigen::Index n) {
        const auto count = static_cast<Eigen::Index>(parents.size());
        check(static_cast<Eigen::Index>(R.shape(0)) == count &&
                  static_cast<Eigen::Index>(p.shape(0)) == count &&
                  static_cast<Eigen::Index>(axes.shape(0)) == count &&
                  revolute.size() == count && columns.size() == count,
              "Chain: every joint array needs one entry per joint");
        check(static_cast<Eigen::Index>(tool_R.shape(0)) == tool_joints.size() &&
                  static_cast<Eigen::Index>(tool_p.shape(0)) == tool_joints.size(),
              "Chain: every tool array needs one entry per tool");
        const auto placement = [](const Placements& Rs, const Points& ps, Eigen::Index i) {
          Eigen::Map<const k::RowMatrix3> Ri(Rs.data() + 9 * i);
          return std::pair<k::Mat3, k::Vec3>(Ri, Eigen::Map<const k::Vec3>(ps.data() + 3 * i));
        };
        std::vector<k::ChainJoint> joints;
        for (Eigen::Index i = 0; i < count; ++i) {
          check(parents[i] >= -1 && parents[i] < i, "Chain: a joint's parent comes before it");
          check(columns[i] >= 0 && columns[i] < n, "Chain: a joint's column is not in 0..n-1");
          const auto [Ri, pi] = placement(R, p, i);
          joints.push_back({static_cast<int>(parents[i]), Ri, pi,
                            Eigen::Map<const k::Vec3>(axes.data() + 3 * i).normalized(),
                            revolute[i] != 0, static_cast<int>(columns[i])});
        }
        std::vector<k::ChainTool> tools;
        for (Eigen::Index t = 0; t < tool_joints.size(); ++t) {
          check(tool_joints[t] >= 0 && tool_joints[t] < count, "Chain: a tool's joint is not one");
          const auto [Rt, pt] = placement(tool_R, tool_p, t);
          tools.push_back({static_cast<int>(tool_joints[t]), Rt, pt});
        }
        new (self) k::Chain(std::move(joints), std::move(tools), static_cast<int>(n));
      }, nb::arg("parents"), nb::arg("R"), nb::arg("p"), nb::arg("axes"), nb::arg("revolute"),
         nb::arg("columns"), nb::arg("tool_joints"), nb::arg("tool_R"), nb::arg("tool_p"),
         nb::arg("n"))
      .def_prop_ro("size", &k::Chain::size, "The doubles update writes.")
      .def("update", [](k::Chain& chain, const k::VectorIn& q, const k::VectorIn& qd,
                        Eigen::Ref<Eigen::VectorXd> out) {
        check(q.size() == chain.n() && qd.size() == chain.n(),
              "Chain.update: q and qd need one value per joint");
        check(out.size() == chain.size(), "Chain.update: out must have size doubles");
        chain.update(q, qd, out);
      }, nb::arg("q"), nb::arg("qd"), nb::arg("out").noconvert(),
         "Per tool, into out: position (3), rotation (3 x 3), J (6 x n), J̇ q̇ (6), row-major.");
  // The parameter structs (rows.hpp, clik.hpp): one read-write attribute per field, the
  // same names in forcectl/_kernels.pyi and in the constraints that fill them.
  nb::class_<k::TrackingParams>(m, "TrackingParams",
                                "The row weights of reference tracking (7.14).")
      .def(nb::init<>())
      .def_rw("wp", &k::TrackingParams::wp, "√Qp, of the position rows.")
      .def_rw("wv", &k::TrackingParams::wv, "√Qv, of the velocity rows.");
  nb::class_<k::ForceParams>(m, "ForceParams",
                             "The force loop (4.14-4.19) and the band it keeps the force in.")
      .def(nb::init<>())
      .def_rw("stiffness", &k::ForceParams::stiffness, "K [N/m], the estimated stiffness.")
      .def_rw("delta1", &k::ForceParams::delta1, "δ1 [s], the dominant time constant.")
      .def_rw("delta2", &k::ForceParams::delta2, "δ2 [s].")
      .def_rw("lower", &k::ForceParams::lower, "f_lb [N]; lower == upper: a reference.")
      .def_rw("upper", &k::ForceParams::upper, "f_ub [N].");
  nb::class_<k::PathLimitsParams>(m, "PathLimitsParams",
                                  "The path-abscissa limits (4.67-4.70).")
      .def(nb::init<>())
      .def_rw("sd_max", &k::PathLimitsParams::sd_max, "ṡ_max [unit of s per s].")
      .def_rw("sdd_max", &k::PathLimitsParams::sdd_max, "s̈_max [unit of s per s²].");
  nb::class_<k::ClikParams>(m, "ClikParams",
                            "The CLIK's gains (4.53) and the normal's reference shift.")
      .def(nb::init<>())
      .def_rw("kp", &k::ClikParams::kp, "Kp [1/s²].")
      .def_rw("kd", &k::ClikParams::kd, "Kd [1/s].")
      .def_rw("depth", &k::ClikParams::depth, "Added to the reference of row x [m].");
  using P = k::RowProgram;
  // an entry reads its params struct every run: the program keeps it alive (keep_alive)
  const auto keeps_params = nb::keep_alive<1, 3>();
  nb::class_<P>(m, "RowProgram",
                "A phase's compiled constraints: each entry writes one constraint's rows at "
                "its place in the stacked block, reading its params struct every run; set "
                "the cycle's inputs, then run.")
      .def(nb::init<>())
      .def("__len__", &P::size)
      .def("add_joint_limits", &P::add_joint_limits, nb::arg("row"), nb::arg("n"))
      .def("add_min_joint_velocity", &P::add_min_joint_velocity, nb::arg("row"), nb::arg("n"))
      .def("add_joint_tracking", &P::add_joint_tracking, nb::arg("row"), nb::arg("n"),
           nb::arg("params"), nb::keep_alive<1, 4>())
      .def("add_path_tracking", &P::add_path_tracking, nb::arg("row"), nb::arg("params"),
           keeps_params)
      .def("add_path_limits", &P::add_path_limits, nb::arg("row"), nb::arg("params"),
           keeps_params)
      .def("add_force", &P::add_force, nb::arg("row"), nb::arg("params"), keeps_params)
      .def("add_clik", &P::add_clik, nb::arg("row"), nb::arg("index"), nb::arg("params"),
           nb::keep_alive<1, 4>())
      .def("set_joints", &P::set_joints, nb::arg("Ts"), nb::arg("q"), nb::arg("qd"),
           nb::arg("q_lower"), nb::arg("q_upper"), nb::arg("qd_max"), nb::arg("qdd_max"))
      .def("set_path", &P::set_path, nb::arg("s"), nb::arg("sd"), nb::arg("s_ref"),
           nb::arg("sd_ref"), nb::arg("g"), nb::arg("G"), nb::arg("dG"), nb::arg("phi_ref"))
      .def("set_tool", &P::set_tool, nb::arg("J"), nb::arg("bias"), nb::arg("x"), nb::arg("xd"))
      .def("set_normal", &P::set_normal, nb::arg("J_n"), nb::arg("bias"), nb::arg("force"))
      .def("set_target", &P::set_target, nb::arg("q_ref"), nb::arg("qd_ref"))
      .def("run", &P::run, nb::arg("A").noconvert(), nb::arg("lower").noconvert(),
           nb::arg("upper").noconvert(), "Every entry's rows into A, lower, upper (in place).");
}
