#pragma once
// What each segment did, as statistics over its frames: the mean and the standard deviation
// of every channel that describes the body rather than where it stands or which way it faces.
// Behavior regimes (vocab/regimes.hpp) group segments by them. Unlike the segment vectors,
// they cover the whole body (legs included) and do not depend on the segment's length.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/segment/segmentation.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Columns of every channel but the root's horizontal position (X, Z) and its rotation
/// about the vertical axis (Yrotation): both skeleton conventions here are Y-up.
std::vector<int> body_channels(const Skeleton& skeleton);

/// One row per segment: the mean of each channel of `channels` over the segment's frames
/// [start, end), then its standard deviation (divisor = frame count). Rotation channels are
/// unwrapped over the whole stream first, so a turn through ±180° is no jump.
Eigen::MatrixXd segment_statistics(const Motion& motion, const std::vector<int>& channels,
                                   const std::vector<Segment>& segments);

/// For each column of segment_statistics' rows: 1 when it is of a rotation channel (degrees).
std::vector<std::uint8_t> statistics_angle_columns(const Skeleton& skeleton, const std::vector<int>& channels);

}  // namespace mv
