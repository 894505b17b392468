// The kernels' array types: small fixed vectors, the row-major blocks numpy makes, and
// read-only views of any layout (so that Python's slices and transposes pass uncopied).
#pragma once

#include <Eigen/Dense>
#include <cstdint>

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

// Where rows are written: a block of rows of the stacked A (row-major), and its bounds.
using RowsOut =
    Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using BoundsOut = Eigen::Ref<Eigen::VectorXd>;

}  // namespace forcectl::kernels
