#include "engine/synth/motion_quality.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "engine/segment/kcs.hpp"
#include "engine/skeleton/euler_angles.hpp"
#include "engine/skeleton/forward_kinematics.hpp"

namespace mv {

namespace {

std::span<const float> row_of(const Motion& motion, Eigen::Index f) {
  return {motion.frames.row(f).data(), static_cast<std::size_t>(motion.frames.cols())};
}

double turn_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double cosine = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

bool is_foot(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  return name.find("foot") != std::string::npos || name.find("toe") != std::string::npos;
}

}  // namespace

FrameSteps frame_steps(const Motion& motion, int stride) {
  const Skeleton& skeleton = motion.skeleton;
  std::vector<int> rotations;
  std::vector<int> rotating;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (is_rotation(joint.channels[c])) rotations.push_back(joint.first_channel + static_cast<int>(c));
    }
    if (std::any_of(joint.channels.begin(), joint.channels.end(), is_rotation)) rotating.push_back(j);
  }
  stride = std::max(stride, 1);
  const Eigen::Index steps = std::max<Eigen::Index>((motion.frames.rows() - 1) / stride, 0);
  FrameSteps out;
  out.channel_rms_deg = Eigen::VectorXd::Zero(steps);
  out.turn_rms_deg = Eigen::VectorXd::Zero(steps);
  out.max_turn_deg = Eigen::VectorXd::Zero(steps);
  const auto rms = [](double sum, std::size_t n) { return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n)); };
  for (Eigen::Index s = 0; s < steps; ++s) {
    const Eigen::Index a = s * stride;
    const Eigen::Index b = a + stride;
    double sum = 0.0;
    for (int c : rotations) {
      const double d = wrapped_degrees(static_cast<double>(motion.frames(b, c)) - motion.frames(a, c));
      sum += d * d;
    }
    out.channel_rms_deg[s] = rms(sum, rotations.size());
    double turns = 0.0, largest = 0.0;
    for (int j : rotating) {
      const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
      const double turn = turn_deg(local_rotation(joint, row_of(motion, a)), local_rotation(joint, row_of(motion, b)));
      turns += turn * turn;
      largest = std::max(largest, turn);
    }
    out.turn_rms_deg[s] = rms(turns, rotating.size());
    out.max_turn_deg[s] = largest;
  }
  return out;
}

FootContacts foot_contacts(const Motion& motion) {
  FootContacts out;
  for (int j = 0; j < motion.skeleton.joint_count(); ++j) {
    if (is_foot(motion.skeleton.joints[static_cast<std::size_t>(j)].name)) out.feet.push_back(j);
  }
  const Eigen::Index n = motion.frames.rows();
  if (out.feet.empty() || n < 2) return out;
  JointPositionsOptions options;
  options.use_end_sites = true;
  out.positions = joint_positions(motion, out.feet, options);
  out.figure_height = std::max(body_height(motion.skeleton), 1e-9);
  const Eigen::Index feet = static_cast<Eigen::Index>(out.feet.size());
  double floor = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < feet; ++k) floor = std::min(floor, out.positions.col(3 * k + 1).minCoeff());
  out.on_floor.resize(n - 1, feet);
  for (Eigen::Index k = 0; k < feet; ++k) {
    for (Eigen::Index f = 0; f + 1 < n; ++f) {
      out.on_floor(f, k) =
          std::max(out.positions(f, 3 * k + 1), out.positions(f + 1, 3 * k + 1)) <= floor + 0.05 * out.figure_height;
    }
  }
  return out;
}

FootSliding foot_sliding(const Motion& motion) {
  FootSliding out;
  const FootContacts contacts = foot_contacts(motion);
  if (contacts.feet.empty() || contacts.on_floor.rows() == 0) return out;
  const Eigen::MatrixXd& p = contacts.positions;
  double distance = 0.0;
  for (Eigen::Index k = 0; k < contacts.on_floor.cols(); ++k) {
    for (Eigen::Index f = 0; f < contacts.on_floor.rows(); ++f) {
      if (!contacts.on_floor(f, k)) continue;
      distance += std::hypot(p(f + 1, 3 * k) - p(f, 3 * k), p(f + 1, 3 * k + 2) - p(f, 3 * k + 2));
      ++out.contacts;
    }
  }
  if (out.contacts > 0) out.speed = distance / (out.contacts * motion.frame_time_s);
  out.heights_per_s = out.speed / contacts.figure_height;
  return out;
}

void plant_feet(Motion& motion) {
  const Joint& root = motion.skeleton.joints.at(0);
  int x_column = -1, z_column = -1;
  for (std::size_t c = 0; c < root.channels.size(); ++c) {
    if (root.channels[c] == ChannelType::Xposition) x_column = root.first_channel + static_cast<int>(c);
    if (root.channels[c] == ChannelType::Zposition) z_column = root.first_channel + static_cast<int>(c);
  }
  if (x_column < 0 || z_column < 0) return;
  const FootContacts contacts = foot_contacts(motion);
  if (contacts.feet.empty() || contacts.on_floor.rows() == 0) return;
  // Moving the root moves every foot alike, so the shift that holds the feet on the floor
  // still is the running sum of their mean slide, taken on the motion as it was.
  const Eigen::MatrixXd& p = contacts.positions;
  double shift_x = 0.0, shift_z = 0.0;
  for (Eigen::Index f = 0; f < contacts.on_floor.rows(); ++f) {
    double slide_x = 0.0, slide_z = 0.0;
    int planted = 0;
    for (Eigen::Index k = 0; k < contacts.on_floor.cols(); ++k) {
      if (!contacts.on_floor(f, k)) continue;
      slide_x += p(f + 1, 3 * k) - p(f, 3 * k);
      slide_z += p(f + 1, 3 * k + 2) - p(f, 3 * k + 2);
      ++planted;
    }
    if (planted > 0) {
      shift_x -= slide_x / planted;
      shift_z -= slide_z / planted;
    }
    motion.frames(f + 1, x_column) += static_cast<float>(shift_x);
    motion.frames(f + 1, z_column) += static_cast<float>(shift_z);
  }
}

}  // namespace mv
