#include "engine/segment/segment_statistics.hpp"

#include <span>
#include <stdexcept>

#include "engine/segment/unwrap.hpp"
#include "engine/skeleton/forward_kinematics.hpp"

namespace mv {

namespace {

std::vector<bool> rotation_columns(const Skeleton& skeleton) {
  std::vector<bool> rotation(static_cast<std::size_t>(skeleton.channel_count()), false);
  for (const Joint& joint : skeleton.joints) {
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      rotation[static_cast<std::size_t>(joint.first_channel) + c] = is_rotation(joint.channels[c]);
    }
  }
  return rotation;
}

}  // namespace

std::vector<int> body_channels(const Skeleton& skeleton) {
  std::vector<int> columns;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const ChannelType type = joint.channels[c];
      const bool place_or_heading =
          joint.parent < 0 && (type == ChannelType::Xposition || type == ChannelType::Zposition || is_rotation(type));
      if (!place_or_heading) columns.push_back(joint.first_channel + static_cast<int>(c));
    }
  }
  return columns;
}

Eigen::MatrixXd segment_statistics(const Motion& motion, const std::vector<int>& channels,
                                   const std::vector<Segment>& segments) {
  const int cols = static_cast<int>(channels.size());
  const std::vector<bool> rotation_column = rotation_columns(motion.skeleton);
  // Unwrap only the rotation channels: a position may move by more than 180 units.
  std::vector<int> rotations, others;
  for (int c = 0; c < cols; ++c) {
    const int column = channels[static_cast<std::size_t>(c)];
    if (column < 0 || column >= motion.frames.cols() || column >= static_cast<int>(rotation_column.size())) {
      throw std::invalid_argument("segment_statistics: channel " + std::to_string(column) + " of " +
                                  std::to_string(motion.frames.cols()));
    }
    (rotation_column[static_cast<std::size_t>(column)] ? rotations : others).push_back(c);
  }
  std::vector<int> rotation_channels;
  for (const int r : rotations) rotation_channels.push_back(channels[static_cast<std::size_t>(r)]);
  const Eigen::MatrixXd angles = unwrapped_columns(motion, rotation_channels);
  Eigen::MatrixXd values(motion.frames.rows(), cols + 3);
  for (std::size_t r = 0; r < rotations.size(); ++r)
    values.col(rotations[r]) = angles.col(static_cast<Eigen::Index>(r));
  for (const int c : others) values.col(c) = motion.frames.col(channels[static_cast<std::size_t>(c)]).cast<double>();
  // The up vector in the root's frame: row 1 of the root's rotation (Rᵀ·e_y).
  const Joint& root = motion.skeleton.joints.at(0);
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) {
    const Eigen::Matrix3d r = local_rotation(
        root, std::span<const float>(motion.frames.row(f).data(), static_cast<std::size_t>(motion.frames.cols())));
    values.block(f, cols, 1, 3) = r.row(1);
  }

  Eigen::MatrixXd out(static_cast<Eigen::Index>(segments.size()), 2 * (cols + 3));
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = segments[s];
    if (seg.start < 0 || seg.end > values.rows() || seg.length() < 1) {
      throw std::invalid_argument("segment_statistics: segment [" + std::to_string(seg.start) + ", " +
                                  std::to_string(seg.end) + ") outside the stream's " + std::to_string(values.rows()) +
                                  " frames");
    }
    const auto frames = values.middleRows(seg.start, seg.length());
    const Eigen::RowVectorXd mean = frames.colwise().mean();
    const Eigen::RowVectorXd variance = (frames.rowwise() - mean).array().square().colwise().mean();
    out.row(static_cast<Eigen::Index>(s)) << mean, variance.array().sqrt().matrix();
  }
  return out;
}

std::vector<std::uint8_t> statistics_angle_columns(const Skeleton& skeleton, const std::vector<int>& channels) {
  const std::vector<bool> rotation = rotation_columns(skeleton);
  std::vector<std::uint8_t> out;
  for (int pass = 0; pass < 2; ++pass) {  // the means, then the standard deviations
    for (const int c : channels) out.push_back(rotation.at(static_cast<std::size_t>(c)) ? 1 : 0);
    out.insert(out.end(), 3, 0);  // the up vector
  }
  return out;
}

std::vector<std::string> statistic_names(const Skeleton& skeleton, const std::vector<int>& channels) {
  const std::vector<std::string> all = skeleton.channel_names();
  std::vector<std::string> names;
  for (const int c : channels) names.push_back(all.at(static_cast<std::size_t>(c)));
  for (const char* axis : {"up.x", "up.y", "up.z"}) names.push_back(axis);
  return names;
}

}  // namespace mv
