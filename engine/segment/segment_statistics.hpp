#pragma once
// What each segment did, as statistics over its frames: the mean and the standard deviation
// of every channel that describes the body rather than where it stands or which way it faces,
// and of the body's tilt (the world's up direction seen from the root, which no heading moves).
// Behavior regimes (vocab/regimes.hpp) group segments by them. Unlike the segment vectors,
// they cover the whole body (legs included) and do not depend on the segment's length.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/segment/segmentation.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Columns of every channel but the root's horizontal position (X, Z) and its rotations: the
/// root's Euler angles mix tilt with heading (Y-up, as every convention here), so the tilt
/// enters as a direction instead (segment_statistics).
std::vector<int> body_channels(const Skeleton& skeleton);

/// Names of the statistics' quantities: the channels' names, then "up.x", "up.y", "up.z".
std::vector<std::string> statistic_names(const Skeleton& skeleton, const std::vector<int>& channels);

/// One row per segment: the mean over the segment's frames [start, end) of each channel of
/// `channels` and of the three components of the world's up vector in the root's frame
/// (R_rootᵀ·(0, 1, 0)), then their standard deviations (divisor = frame count). Rotation
/// channels are unwrapped over the whole stream first, so a turn through ±180° is no jump.
Eigen::MatrixXd segment_statistics(const Motion& motion, const std::vector<int>& channels,
                                   const std::vector<Segment>& segments);

/// For each column of segment_statistics' rows: 1 when it is of a rotation channel (degrees).
/// The up components are directions, not angles: 0.
std::vector<std::uint8_t> statistics_angle_columns(const Skeleton& skeleton, const std::vector<int>& channels);

}  // namespace mv
