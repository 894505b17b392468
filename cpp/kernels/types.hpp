// The kernels' array types: small fixed vectors, the row-major blocks numpy makes, and
// read-only views of any layout (so that Python's slices and transposes pass uncopied).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>

namespace forcectl::kernels {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using RowMatrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>;
using Indices = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;

using StridedMatrix =
    Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using StridedVector = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<Eigen::Dynamic>>;
using VectorIn = Eigen::Ref<const Eigen::VectorXd>;
// a 3-vector read where it lies: a numpy column of a rotation (stride 3) passes uncopied
// (nanobind's by-value casters would copy it through numpy; so they would a 3 × 3 in
// column-major order, hence RowMatrix3 for rotations)
using Vec3In = Eigen::Ref<const Vec3, 0, Eigen::InnerStride<>>;

// Where rows are written: a block of rows of the stacked A (row-major), and its bounds.
using RowsOut =
    Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using BoundsOut = Eigen::Ref<Eigen::VectorXd>;

// A parameter struct's field not yet set (rows.hpp): NaN, which the rows then carry.
constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

}  // namespace forcectl::kernels
