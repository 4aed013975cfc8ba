// Forward kinematics of the real CMU take 86_01 read through the ASF/AMC reader.
//
// Bone lengths are constant under any rotation convention, so they cannot catch a
// transposed or mis-ordered rotation. Three plausibility checks on a human walking can
// (reference reading, method notes): the thorax stays above the root, the head top is
// about 1.57 m above the lowest toe, and while walking the slower (stance) foot is nearly
// still. Each rotation-convention mistake below must fail at least one of them.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/asf_amc.hpp"

namespace mv {
namespace {

const std::string kSample = MV_SAMPLE_DATA_DIR;
/// CMU's ASF length unit is 1/0.45 inch (`:units length 0.45`).
constexpr double kMetresPerAsfUnit = 0.0254 / 0.45;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Bone lengths read straight from the ASF text, independently of the reader under test.
std::map<std::string, double> asf_lengths(const std::string& text) {
  std::map<std::string, double> lengths;
  std::istringstream in(text);
  std::string line, name;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "name") words >> name;
    if (key == "length" && !name.empty()) words >> lengths[name];
  }
  return lengths;
}

/// Half-open frame range of the first `walk` row of the labels CSV.
std::pair<int, int> first_walk(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    if (fields.size() == 4 && fields[3].rfind("walk", 0) == 0) return {std::stoi(fields[1]), std::stoi(fields[2])};
  }
  ADD_FAILURE() << "no walk label";
  return {0, 0};
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct Plausibility {
  /// Fraction of frames with the thorax's tip above the root (y up).
  double thorax_above_root = 0.0;
  /// Median over frames of head top height above the lowest toe tip, metres.
  double head_height_m = 0.0;
  /// Median over the walk of the slower foot's speed (foot bone tip = ball), m/s.
  double slower_foot_speed_mps = 0.0;

  /// The bounds from the method notes (100 %, ~1.57 m, ~0.07 m/s).
  bool plausible() const {
    return thorax_above_root >= 0.999 && head_height_m > 1.5 && head_height_m < 1.7 && slower_foot_speed_mps < 0.2;
  }
};

std::ostream& operator<<(std::ostream& out, const Plausibility& p) {
  return out << "thorax above root " << p.thorax_above_root << ", head height " << p.head_height_m << " m, slower foot "
             << p.slower_foot_speed_mps << " m/s";
}

class Take86 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asf_text_ = new std::string(slurp(kSample + "/86.asf"));
    motion_ = new Motion(io::read_amc(kSample + "/86_01.amc", io::read_asf(kSample + "/86.asf")));
    walk_ = first_walk(slurp(kSample + "/86_01.labels.csv"));
  }
  static void TearDownTestSuite() {
    delete motion_;
    delete asf_text_;
  }

  static int joint(const Motion& motion, std::string_view name) {
    const int j = motion.skeleton.find_joint(name);
    EXPECT_GE(j, 0) << name;
    return j;
  }

  static Pose pose_at(const Motion& motion, int frame) {
    Pose pose;
    forward_kinematics(motion.skeleton, std::span<const float>(motion.frames.row(frame).data(), motion.frames.cols()),
                       pose);
    return pose;
  }

  static Plausibility measure(const Motion& motion) {
    const double unit = kMetresPerAsfUnit;
    const int root = joint(motion, "root"), lowerneck = joint(motion, "lowerneck");
    const int head = joint(motion, "head"), ltoes = joint(motion, "ltoes"), rtoes = joint(motion, "rtoes");
    int above = 0;
    std::vector<double> heights, speeds;
    Eigen::Vector3d left_before = Eigen::Vector3d::Zero(), right_before = Eigen::Vector3d::Zero();
    for (int f = 0; f < motion.frame_count(); ++f) {
      const Pose pose = pose_at(motion, f);
      // lowerneck starts at the thorax's tip.
      above += pose.position[lowerneck].y() > pose.position[root].y();
      const double lowest_toe = std::min(pose.end_site[ltoes].y(), pose.end_site[rtoes].y());
      heights.push_back(unit * (pose.end_site[head].y() - lowest_toe));
      // The toes start at the foot bone's tip.
      const Eigen::Vector3d left = unit * pose.position[ltoes], right = unit * pose.position[rtoes];
      if (f > walk_.first && f < walk_.second) {
        speeds.push_back(std::min((left - left_before).norm(), (right - right_before).norm()) / motion.frame_time_s);
      }
      left_before = left;
      right_before = right;
    }
    return {above / static_cast<double>(motion.frame_count()), median(heights), median(speeds)};
  }

  static std::string* asf_text_;
  static Motion* motion_;
  static std::pair<int, int> walk_;
};

std::string* Take86::asf_text_ = nullptr;
Motion* Take86::motion_ = nullptr;
std::pair<int, int> Take86::walk_;

/// Largest relative error over all bones and frames of |bone tip - bone start| against
/// the ASF length (metres). A bone's tip is where its children start, or its end site.
double worst_bone_length_error(const Motion& motion, const std::map<std::string, double>& lengths) {
  const Skeleton& skeleton = motion.skeleton;
  double worst = 0.0;
  Pose pose;
  for (int f = 0; f < motion.frame_count(); ++f) {
    forward_kinematics(skeleton, std::span<const float>(motion.frames.row(f).data(), motion.frames.cols()), pose);
    for (int j = 1; j < skeleton.joint_count(); ++j) {
      const double expected = lengths.at(skeleton.joints[j].name) * kMetresPerAsfUnit;
      std::vector<Eigen::Vector3d> tips;
      for (int c = 0; c < skeleton.joint_count(); ++c) {
        if (skeleton.joints[c].parent == j) tips.push_back(pose.position[c]);
      }
      if (skeleton.joints[j].end_site) tips.push_back(pose.end_site[j]);
      EXPECT_FALSE(tips.empty()) << skeleton.joints[j].name;
      for (const Eigen::Vector3d& tip : tips) {
        const double length = (tip - pose.position[j]).norm() * *skeleton.metres_per_unit;
        worst = std::max(worst, std::abs(length - expected) / expected);
      }
    }
  }
  return worst;
}

TEST_F(Take86, BoneLengthsAreTheAsfLengthsInEveryFrame) {
  const std::map<std::string, double> lengths = asf_lengths(*asf_text_);
  ASSERT_EQ(lengths.size(), 30u);
  ASSERT_EQ(motion_->frame_count(), 4579);
  EXPECT_LT(worst_bone_length_error(*motion_, lengths), 1e-6);
  // Children of the root start at the root in every frame.
  for (int f = 0; f < motion_->frame_count(); f += 97) {
    const Pose pose = pose_at(*motion_, f);
    EXPECT_LT((pose.position[joint(*motion_, "lhipjoint")] - pose.position[0]).norm(), 1e-12);
    EXPECT_LT((pose.position[joint(*motion_, "lowerback")] - pose.position[0]).norm(), 1e-12);
  }
}

TEST_F(Take86, WalkingHumanIsPlausible) {
  ASSERT_EQ(walk_, (std::pair<int, int>(0, 550)));
  const Plausibility p = measure(*motion_);
  EXPECT_GE(p.thorax_above_root, 0.999) << p;  // method notes: 100 %
  EXPECT_GT(p.head_height_m, 1.5) << p;        // method notes: ~1.57 m
  EXPECT_LT(p.head_height_m, 1.7) << p;
  EXPECT_LT(p.slower_foot_speed_mps, 0.2) << p;  // method notes: ~0.07 m/s
  EXPECT_GT(p.slower_foot_speed_mps, 0.0) << p;  // the take is not frozen
  EXPECT_TRUE(p.plausible()) << p;
}

// The variants below are the conventions a reader could plausibly get wrong. Each keeps
// every bone length (the first assertion shows the trap) and must fail plausibility.

Motion transposed_axis(Motion motion) {
  for (Joint& j : motion.skeleton.joints) j.axis.transposeInPlace();  // L = C^T M C
  return motion;
}

/// Rotations composed in listed dof order (M = Rx Ry Rz for `rx ry rz`), i.e. the
/// channel list not reversed: reverse each joint's rotation channels and their columns.
Motion dofs_not_reversed(Motion motion) {
  for (Joint& j : motion.skeleton.joints) {
    std::vector<int> slots;
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      if (is_rotation(j.channels[c])) slots.push_back(static_cast<int>(c));
    }
    for (std::size_t k = 0; k < slots.size() / 2; ++k) {
      const int a = slots[k], b = slots[slots.size() - 1 - k];
      std::swap(j.channels[a], j.channels[b]);
      motion.frames.col(j.first_channel + a).swap(motion.frames.col(j.first_channel + b));
    }
  }
  return motion;
}

/// Every rotation angle's sign flipped.
Motion negated_angles(Motion motion) {
  for (const Joint& j : motion.skeleton.joints) {
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      if (is_rotation(j.channels[c])) motion.frames.col(j.first_channel + static_cast<int>(c)) *= -1.0f;
    }
  }
  return motion;
}

/// M^T: Rx(-x) Ry(-y) Rz(-z) = (Rz(z) Ry(y) Rx(x))^T.
Motion transposed_motion(const Motion& motion) { return negated_angles(dofs_not_reversed(motion)); }

TEST_F(Take86, RotationConventionBugsFailPlausibility) {
  const std::map<std::string, double> lengths = asf_lengths(*asf_text_);
  const std::vector<std::pair<std::string, Motion>> variants = {
      {"C transposed", transposed_axis(*motion_)},
      {"M transposed", transposed_motion(*motion_)},
      {"dofs composed as listed", dofs_not_reversed(*motion_)},
      {"angles negated", negated_angles(*motion_)}};
  for (const auto& [name, variant] : variants) {
    EXPECT_LT(worst_bone_length_error(variant, lengths), 1e-6) << name << ": bone lengths cannot tell";
    const Plausibility p = measure(variant);
    EXPECT_FALSE(p.plausible()) << name << " passed: " << p;
  }
}

}  // namespace
}  // namespace mv
