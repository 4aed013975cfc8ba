#include "engine/synth/body_curves.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include "engine/segment/unwrap.hpp"
#include "engine/skeleton/euler_angles.hpp"
#include "engine/skeleton/forward_kinematics.hpp"

namespace mv {

namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

/// Rotation about the world's up axis: R_y(h)·e_z = (sin h, 0, cos h).
Eigen::Matrix3d heading_rotation(double heading_rad) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

/// A joint's rotation channels in file order as axes; `ok` when there are three, distinct.
RotationOrder rotation_order(const Joint& joint, bool& ok) {
  RotationOrder order{};
  int n = 0;
  for (ChannelType type : joint.channels) {
    if (!is_rotation(type)) continue;
    if (n == 3) {
      ok = false;
      return order;
    }
    order[static_cast<std::size_t>(n++)] = channel_axis(type);
  }
  ok = n == 3 && order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
  return order;
}

bool has_all_positions(const Joint& joint) {
  int mask = 0;
  for (ChannelType type : joint.channels) {
    if (!is_rotation(type)) mask |= 1 << channel_axis(type);
  }
  return mask == 7;
}

std::span<const float> row_of(const FrameMatrix& frames, Eigen::Index f) {
  return {frames.row(f).data(), static_cast<std::size_t>(frames.cols())};
}

Eigen::Vector4d coefficients(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Eigen::Quaterniond quaternion_at(const Eigen::MatrixXd& curves, Eigen::Index f, int column) {
  Eigen::Quaterniond q(curves(f, column), curves(f, column + 1), curves(f, column + 2), curves(f, column + 3));
  if (q.norm() < 1e-9) return Eigen::Quaterniond::Identity();
  return q.normalized();
}

// Writes q's coefficients at (f, column) with the sign nearer frame f - 1's (frame 0: w >= 0).
void put_continuous(Eigen::MatrixXd& curves, Eigen::Index f, int column, Eigen::Quaterniond q) {
  const bool flip = f == 0 ? q.w() < 0.0 : coefficients(q).dot(curves.block<1, 4>(f - 1, column).transpose()) < 0.0;
  if (flip) q.coeffs() = -q.coeffs();
  curves.block(f, column, 1, 4) = coefficients(q).transpose();
}

// The channel angles of `joint` whose local rotation (C·R·Cᵀ) is `local`, nearest `previous`.
Eigen::Vector3d channel_angles(const Joint& joint, const RotationOrder& order, const Eigen::Matrix3d& local,
                               const Eigen::Vector3d* previous) {
  const Eigen::Matrix3d channel = joint.axis.transpose() * local * joint.axis;
  return previous == nullptr ? euler_angles_from_matrix(channel, order) : euler_angles_near(channel, order, *previous);
}

// Writes the three rotation channels of `joint` (in its channel order) into `row`.
void put_rotation(const Joint& joint, const Eigen::Vector3d& angles, FrameMatrix& frames, Eigen::Index f) {
  for (std::size_t c = 0, a = 0; c < joint.channels.size(); ++c) {
    if (is_rotation(joint.channels[c])) {
      frames(f, joint.first_channel + static_cast<int>(c)) = static_cast<float>(angles[static_cast<Eigen::Index>(a++)]);
    }
  }
}

}  // namespace

std::vector<int> BodyLayout::quaternions() const {
  std::vector<int> out;
  for (std::size_t j = 0; j < joints.size(); ++j) out.push_back(rotation(j));
  if (root_travels) out.push_back(tilt());
  return out;
}

BodyLayout body_layout(const Skeleton& skeleton) {
  BodyLayout layout;
  bool three_rotations = false;
  rotation_order(skeleton.joints.at(0), three_rotations);
  layout.root_travels = three_rotations && has_all_positions(skeleton.joints[0]);
  for (int j = layout.root_travels ? 1 : 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    bool rotates_freely = false;
    rotation_order(joint, rotates_freely);
    if (rotates_freely) layout.joints.push_back(j);
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (rotates_freely && is_rotation(joint.channels[c])) continue;
      layout.channels.push_back(joint.first_channel + static_cast<int>(c));
      layout.is_angle.push_back(is_rotation(joint.channels[c]) ? 1 : 0);
    }
  }
  return layout;
}

Eigen::MatrixXd body_curves(const Motion& motion, const BodyLayout& layout) {
  const Eigen::Index n = motion.frames.rows();
  Eigen::MatrixXd out(n, layout.values());
  std::vector<int> angle_columns;
  for (std::size_t c = 0; c < layout.channels.size(); ++c) {
    if (layout.is_angle[c]) angle_columns.push_back(layout.channels[c]);
  }
  const Eigen::MatrixXd angles = unwrapped_columns(motion, angle_columns);
  for (std::size_t c = 0, a = 0; c < layout.channels.size(); ++c) {
    out.col(static_cast<Eigen::Index>(c)) = layout.is_angle[c]
                                                ? Eigen::VectorXd(angles.col(static_cast<Eigen::Index>(a++)))
                                                : Eigen::VectorXd(motion.frames.col(layout.channels[c]).cast<double>());
  }
  for (Eigen::Index f = 0; f < n; ++f) {
    for (std::size_t j = 0; j < layout.joints.size(); ++j) {
      const Joint& joint = motion.skeleton.joints[static_cast<std::size_t>(layout.joints[j])];
      put_continuous(out, f, layout.rotation(j), Eigen::Quaterniond(local_rotation(joint, row_of(motion.frames, f))));
    }
  }
  if (!layout.root_travels || n == 0) return out;

  const Joint& root = motion.skeleton.joints[0];
  Eigen::VectorXd heading(n);
  Eigen::MatrixXd position(n, 3);
  for (Eigen::Index f = 0; f < n; ++f) {
    const std::span<const float> row = row_of(motion.frames, f);
    const Eigen::Matrix3d rotation = local_rotation(root, row);
    Eigen::Vector3d p = root.offset;
    for (std::size_t c = 0; c < root.channels.size(); ++c) {
      if (!is_rotation(root.channels[c])) p[channel_axis(root.channels[c])] += row[root.first_channel + c];
    }
    position.row(f) = p.transpose();
    const double raw = std::atan2(rotation(0, 2), rotation(2, 2));
    heading[f] = f == 0 ? raw : heading[f - 1] + std::remainder(raw - heading[f - 1], 2.0 * std::numbers::pi);
    out(f, layout.height()) = p.y();
    put_continuous(out, f, layout.tilt(), Eigen::Quaterniond(heading_rotation(heading[f]).transpose() * rotation));
  }
  // Forward differences, the last frame repeating the one before: play_body_curves steps
  // from frame f to f + 1 with frame f's rates, so a capture plays back as itself.
  const double dt = motion.frame_time_s;
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::Index before = std::min<Eigen::Index>(f, std::max<Eigen::Index>(n - 2, 0));
    const Eigen::Index after = std::min<Eigen::Index>(before + 1, n - 1);
    const double span_s = std::max<Eigen::Index>(after - before, 1) * dt;
    const Eigen::Vector3d world = (position.row(after) - position.row(before)).transpose() / span_s;
    const Eigen::Vector3d local =
        heading_rotation(heading[before]).transpose() * Eigen::Vector3d(world.x(), 0.0, world.z());
    out(f, layout.velocity()) = local.x();
    out(f, layout.velocity() + 1) = local.z();
    out(f, layout.turn_rate()) = (heading[after] - heading[before]) / span_s / kRadiansPerDegree;
  }
  return out;
}

Eigen::MatrixXf segment_body_curves(const Eigen::MatrixXd& curves, const BodyLayout& layout,
                                    const std::vector<Segment>& segments, int normalized_frames) {
  Eigen::MatrixXf out = normalize_segments(curves, segments, normalized_frames);
  const Eigen::Index values = layout.values();
  const std::vector<int> quaternions = layout.quaternions();
  // Each quaternion's reference: the average rotation of the stream (the leading eigenvector
  // of Σ q·qᵀ, which no sign changes), its w >= 0. A segment takes the sign that agrees with
  // it, so that every exemplar of every stream mixes on the same side.
  std::vector<Eigen::Vector4d> references;
  for (int q : quaternions) {
    const Eigen::MatrixXd block = curves.middleCols(q, 4);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(block.transpose() * block);
    Eigen::Vector4d reference = solver.eigenvectors().col(3);
    if (reference[0] < 0.0) reference = -reference;
    references.push_back(reference);
  }
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> frames(normalized_frames, values);
  for (Eigen::Index s = 0; s < out.rows(); ++s) {
    Eigen::Map<Eigen::RowVectorXf>(frames.data(), frames.size()) = out.row(s);
    for (std::size_t c = 0; c < layout.channels.size(); ++c) {
      if (!layout.is_angle[c]) continue;
      const double mean = frames.col(static_cast<Eigen::Index>(c)).cast<double>().mean();
      frames.col(static_cast<Eigen::Index>(c)).array() -= static_cast<float>(mean - wrapped_degrees(mean));
    }
    for (std::size_t i = 0; i < quaternions.size(); ++i) {
      const Eigen::Vector4d mean = frames.middleCols(quaternions[i], 4).cast<double>().colwise().mean().transpose();
      if (mean.dot(references[i]) < 0.0) frames.middleCols(quaternions[i], 4) *= -1.0f;
    }
    out.row(s) = Eigen::Map<const Eigen::RowVectorXf>(frames.data(), frames.size());
  }
  return out;
}

Skeleton with_heading_first(const Skeleton& skeleton) {
  Skeleton out = skeleton;
  if (!body_layout(skeleton).root_travels) return out;
  const ChannelType heading_first[] = {ChannelType::Yrotation, ChannelType::Xrotation, ChannelType::Zrotation};
  int next = 0;
  for (ChannelType& type : out.joints[0].channels) {
    if (is_rotation(type)) type = heading_first[next++];
  }
  return out;
}

FrameMatrix play_body_curves(const Skeleton& skeleton, const BodyLayout& layout, const Eigen::MatrixXd& curves,
                             double fps) {
  FrameMatrix frames = FrameMatrix::Zero(curves.rows(), skeleton.channel_count());
  for (std::size_t c = 0; c < layout.channels.size(); ++c) {
    frames.col(layout.channels[c]) = curves.col(static_cast<Eigen::Index>(c)).cast<float>();
  }
  std::vector<RotationOrder> orders;
  for (int j : layout.joints) {
    bool ok = false;
    orders.push_back(rotation_order(skeleton.joints[static_cast<std::size_t>(j)], ok));
  }
  std::vector<Eigen::Vector3d> previous(layout.joints.size() + 1, Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < curves.rows(); ++f) {
    for (std::size_t j = 0; j < layout.joints.size(); ++j) {
      const Joint& joint = skeleton.joints[static_cast<std::size_t>(layout.joints[j])];
      const Eigen::Matrix3d local = quaternion_at(curves, f, layout.rotation(j)).toRotationMatrix();
      previous[j] = channel_angles(joint, orders[j], local, f == 0 ? nullptr : &previous[j]);
      put_rotation(joint, previous[j], frames, f);
    }
  }
  if (!layout.root_travels) return frames;
  const Joint& root = skeleton.joints[0];
  bool ok = false;
  const RotationOrder order = rotation_order(root, ok);
  const double dt = 1.0 / fps;
  double heading_rad = 0.0;
  Eigen::Vector2d ground = Eigen::Vector2d::Zero();  // world x, z
  Eigen::Vector3d& previous_root = previous.back();
  for (Eigen::Index f = 0; f < curves.rows(); ++f) {
    const Eigen::Matrix3d heading = heading_rotation(heading_rad);
    const Eigen::Matrix3d rotation = heading * quaternion_at(curves, f, layout.tilt()).toRotationMatrix();
    previous_root = channel_angles(root, order, rotation, f == 0 ? nullptr : &previous_root);
    put_rotation(root, previous_root, frames, f);
    const Eigen::Vector3d world(ground.x(), curves(f, layout.height()), ground.y());
    for (std::size_t c = 0; c < root.channels.size(); ++c) {
      const ChannelType type = root.channels[c];
      if (!is_rotation(type)) {
        frames(f, root.first_channel + static_cast<int>(c)) =
            static_cast<float>(world[channel_axis(type)] - root.offset[channel_axis(type)]);
      }
    }
    const Eigen::Vector3d velocity =
        heading * Eigen::Vector3d(curves(f, layout.velocity()), 0.0, curves(f, layout.velocity() + 1));
    ground += dt * Eigen::Vector2d(velocity.x(), velocity.z());
    heading_rad += dt * curves(f, layout.turn_rate()) * kRadiansPerDegree;
  }
  return frames;
}

}  // namespace mv
