// Whole-body curves: a capture played back from its own curves is the capture again, up to
// where it starts and which way it faces at first.

#include "engine/synth/body_curves.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <span>

#include "engine/skeleton/euler_angles.hpp"
#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/motion_file.hpp"

namespace mv {
namespace {

std::span<const float> row_of(const FrameMatrix& frames, Eigen::Index f) {
  return {frames.row(f).data(), static_cast<std::size_t>(frames.cols())};
}

// The capture and its playback, both as Motions.
struct Played {
  Motion capture;
  Motion played;
  BodyLayout layout;
};

Played play_back(const std::string& file) {
  Played p;
  p.capture = io::read_motion_file(std::string(MV_SAMPLE_DATA_DIR) + "/" + file);
  p.layout = body_layout(p.capture.skeleton);
  p.played = p.capture;
  p.played.frames = play_body_curves(p.capture.skeleton, p.layout, body_curves(p.capture, p.layout), p.capture.fps());
  return p;
}

double path_length(const Eigen::MatrixXd& root) {
  double length = 0.0;
  for (Eigen::Index f = 1; f < root.rows(); ++f) {
    length += std::hypot(root(f, 0) - root(f - 1, 0), root(f, 2) - root(f - 1, 2));
  }
  return length;
}

void expect_same_body(const Played& p) {
  ASSERT_TRUE(p.layout.root_travels);
  const Joint& root = p.capture.skeleton.joints[0];
  const int root_index[] = {0};
  const Eigen::MatrixXd before = joint_positions(p.capture, root_index);
  const Eigen::MatrixXd after = joint_positions(p.played, root_index);
  for (Eigen::Index f = 0; f < p.capture.frames.rows(); f += 7) {
    // Every other joint turns as in the capture (its channels up to whole turns and the
    // other Euler solution).
    for (std::size_t j = 1; j < p.capture.skeleton.joints.size(); ++j) {
      const Joint& joint = p.capture.skeleton.joints[j];
      const Eigen::Matrix3d a = local_rotation(joint, row_of(p.capture.frames, f));
      const Eigen::Matrix3d b = local_rotation(joint, row_of(p.played.frames, f));
      EXPECT_LT((a - b).norm(), 1e-4) << "frame " << f << " joint " << joint.name;
    }
    // The root's height and tilt (the world's up seen from the root) are the capture's.
    EXPECT_NEAR(after(f, 1), before(f, 1), 1e-3) << "frame " << f;
    const Eigen::Vector3d up_before =
        local_rotation(root, row_of(p.capture.frames, f)).transpose() * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d up_after =
        local_rotation(root, row_of(p.played.frames, f)).transpose() * Eigen::Vector3d::UnitY();
    EXPECT_LT((up_before - up_after).norm(), 1e-4) << "frame " << f;
  }
  // The path is integrated from velocities: the same length within 1 %.
  EXPECT_NEAR(path_length(after), path_length(before), 0.01 * path_length(before));
}

TEST(BodyCurves, AnAsfAmcCapturePlaysBackAsItself) { expect_same_body(play_back("86_01.amc")); }

TEST(BodyCurves, ABvhCapturePlaysBackAsItself) { expect_same_body(play_back("05_01.bvh")); }

TEST(BodyCurves, SegmentAnglesAreCentredAndTiltsShareASign) {
  Motion m = io::read_motion_file(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc");
  const BodyLayout layout = body_layout(m.skeleton);
  Eigen::MatrixXd curves = body_curves(m, layout);
  ASSERT_TRUE(layout.is_angle[0]);  // the first carried channel is a hinge's angle
  curves.col(0).array() += 720.0;   // two whole turns, as an unwrapping may leave them
  const Eigen::MatrixXf segments = segment_body_curves(curves, layout, {{0, 50, 0}, {50, 120, 0}}, 10);
  ASSERT_EQ(segments.cols(), 10 * layout.values());
  for (Eigen::Index s = 0; s < segments.rows(); ++s) {
    double mean = 0.0, w = 0.0;
    for (int f = 0; f < 10; ++f) {
      mean += segments(s, f * layout.values()) / 10.0;
      w += segments(s, f * layout.values() + layout.tilt()) / 10.0;
    }
    EXPECT_GT(mean, -180.0);
    EXPECT_LE(mean, 180.0);
    EXPECT_GT(w, 0.0);
  }
}

}  // namespace
}  // namespace mv
