#pragma once
// Angle unwrapping along time: Euler channels jump by ±360° when they cross ±180°;
// segment vectors and splines need continuous curves.

#include <Eigen/Core>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// For every column (degrees), adds multiples of 360 so that consecutive rows never
/// differ by more than 180. Row 0 is unchanged.
void unwrap_degrees(Eigen::MatrixXd& angles);

/// The stream's `columns` (rotation channels, degrees) as doubles, unwrapped along time.
Eigen::MatrixXd unwrapped_columns(const Motion& motion, const std::vector<int>& columns);

}  // namespace mv
