#pragma once
// The matrix types every manifold function speaks. Points are rows in temporal order and
// are stored row-major, so one point is contiguous (distance kernels read whole points).

#include <Eigen/Core>

namespace mv {

/// One point per row (row i = the i-th frame or segment in temporal order), double.
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// All-pairs geodesic distances, row s = distances from source s. float32 halves the
/// dominant memory of the method (N×N); values are summed in double and rounded once.
using GeodesicMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace mv
