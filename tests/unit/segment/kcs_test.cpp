#include "engine/segment/kcs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/segment/segmentation.hpp"
#include "joints.hpp"

namespace mv {
namespace {

// A root with one arm: shoulder (swinging about Z), elbow (bending about Z), hand.
Skeleton arm_skeleton() {
  Skeleton s;
  test::add_joint(s, "root", -1, Eigen::Vector3d(0, 100, 0), test::kRootChannels);
  test::add_joint(s, "shoulder", 0, Eigen::Vector3d(0, 50, 0), test::kZxy);
  test::add_joint(s, "elbow", 1, Eigen::Vector3d(30, 0, 0), test::kZxy);
  test::add_joint(s, "hand", 2, Eigen::Vector3d(25, 0, 0), {});
  s.joints[3].end_site = Eigen::Vector3d(8, 0, 0);
  s.validate();
  return s;
}

ResolvedProfile arm_profile() {
  ResolvedProfile p;
  p.name = "arm";
  p.substructures = {{"arm", {1, 2, 3}}};
  p.dof_columns = {6, 7, 8, 9, 10, 11};
  return p;
}

// Reach out / return strokes: the shoulder swings 0 -> 80 degrees and back with a
// raised-cosine profile of `stroke` frames per half; the root walks and turns meanwhile
// (which the root-frame centroid must ignore). Boundaries belong at every stroke end.
Motion reaching_motion(int strokes, int stroke) {
  Motion m;
  m.skeleton = arm_skeleton();
  m.frame_time_s = 1.0 / 120.0;
  const int n = strokes * stroke + 1;
  m.frames = FrameMatrix::Zero(n, m.skeleton.channel_count());
  for (int f = 0; f < n; ++f) {
    const double phase = static_cast<double>(f % (2 * stroke)) / stroke;  // 0..2
    const double s = phase <= 1 ? phase : 2 - phase;
    const double amount = 0.5 - 0.5 * std::cos(std::numbers::pi * s);
    m.frames(f, 0) = static_cast<float>(0.8 * f);        // walking
    m.frames(f, 3) = static_cast<float>(0.3 * f);        // turning
    m.frames(f, 6) = static_cast<float>(80.0 * amount);  // shoulder swing
    m.frames(f, 9) = static_cast<float>(30.0 * amount);  // elbow follows
  }
  return m;
}

TEST(Kcs, PlacesEveryReachBoundaryWithinThreeFrames) {
  const int stroke = 90;
  const Motion m = reaching_motion(8, stroke);
  const ResolvedProfile profile = arm_profile();
  const std::vector<Eigen::MatrixX3d> c = substructure_centroids(m, profile, 0);
  const std::vector<int> b = kcs_boundaries(c[0], /*threshold=*/5.0, /*window=*/20);
  ASSERT_EQ(b.size(), 8u);  // every stroke end, the last one on the stream's final frame
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], stroke * static_cast<int>(i + 1), 3) << i;
}

TEST(Kcs, PlacesCircleBoundariesAtHalfTurns) {
  // The hand draws circles (shoulder Z and Y rotation in quadrature); the centroid is
  // farthest from where the last boundary was half a turn later.
  Motion m;
  m.skeleton = arm_skeleton();
  const int period = 120, n = 4 * period + 1;
  m.frames = FrameMatrix::Zero(n, m.skeleton.channel_count());
  for (int f = 0; f < n; ++f) {
    const double a = 2 * std::numbers::pi * f / period;
    m.frames(f, 6) = static_cast<float>(30 * std::cos(a));
    m.frames(f, 8) = static_cast<float>(30 * std::sin(a));
  }
  const std::vector<Eigen::MatrixX3d> c = substructure_centroids(m, arm_profile(), 0);
  const std::vector<int> b = kcs_boundaries(c[0], 5.0, 20);
  ASSERT_EQ(b.size(), 8u);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], period / 2 * static_cast<int>(i + 1), 3) << i;
}

TEST(Kcs, NoBoundaryBelowThreshold) {
  const Motion m = reaching_motion(4, 90);
  const std::vector<Eigen::MatrixX3d> c = substructure_centroids(m, arm_profile(), 0);
  EXPECT_TRUE(kcs_boundaries(c[0], 1e6, 20).empty());
}

TEST(Kcs, CentroidIsInTheRootFrame) {
  // Root translation and heading change every frame, the arm does not move: the centroid
  // must stay put.
  Motion m = reaching_motion(2, 60);
  m.frames.col(6).setZero();
  m.frames.col(9).setZero();
  const std::vector<Eigen::MatrixX3d> c = substructure_centroids(m, arm_profile(), 0);
  for (Eigen::Index f = 1; f < c[0].rows(); ++f) EXPECT_LT((c[0].row(f) - c[0].row(0)).norm(), 1e-4);
  // Joint positions: shoulder (0,50,0), elbow (30,50,0), hand (55,50,0) -> mean (85/3, 50, 0).
  EXPECT_NEAR(c[0](0, 0), 85.0 / 3, 1e-4);
  EXPECT_NEAR(c[0](0, 1), 50.0, 1e-4);
}

// A stroke out to a plateau (0.5 s to 1 s) and back, sampled at `fps`: x = 2t up to 0.5 s,
// then 1 + jitter whose amplitude grows from 0 to 0.001 (20 Hz), then down to 0 at 1.5 s and
// still until 2 s. The far end of the stroke starts at 0.5 s; the return ends at 1.5 s.
Eigen::MatrixX3d plateau_stroke(double fps) {
  const int n = static_cast<int>(std::lround(2.0 * fps)) + 1;
  Eigen::MatrixX3d c = Eigen::MatrixX3d::Zero(n, 3);
  for (int f = 0; f < n; ++f) {
    const double t = f / fps;
    if (t <= 0.5)
      c(f, 0) = 2 * t;
    else if (t <= 1.0)
      c(f, 0) = 1 + 0.001 * (t - 0.5) / 0.5 * std::sin(2 * std::numbers::pi * 20 * (t - 0.5));
    else if (t <= 1.5)
      c(f, 0) = 1 - 2 * (t - 1);
  }
  return c;
}

TEST(Kcs, TieToleranceFindsAPlateauStartAtAnyFrameRate) {
  // Threshold 0.5, tolerance 1 % of it (0.005, above the 0.002 jitter range), window 0.25 s.
  // The first frame within 0.005 of its window's maximum (<= 1.0005) needs x >= 0.9955, so
  // t = 0.5 s; the return reaches 0.995 of its distance 1 at 1.4975 s, so t = 1.5 s.
  for (const double fps : {120.0, 30.0}) {
    const int window = static_cast<int>(std::lround(0.25 * fps));
    const std::vector<int> b = kcs_boundaries(plateau_stroke(fps), 0.5, window, 0.005);
    ASSERT_EQ(b.size(), 2u) << fps << " Hz";
    EXPECT_EQ(b[0], static_cast<int>(std::lround(0.5 * fps))) << fps << " Hz";
    EXPECT_EQ(b[1], static_cast<int>(std::lround(1.5 * fps))) << fps << " Hz";
  }
  // The strict maximum (method-notes) follows the jitter: the highest wiggle is in the
  // plateau's second half, where the amplitude is above 0.0005 and the first half's below.
  const std::vector<int> strict = kcs_boundaries(plateau_stroke(120.0), 0.5, 30);
  ASSERT_FALSE(strict.empty());
  EXPECT_GT(strict[0], 90);
}

TEST(MergeBoundaries, GroupsWithinGapBecomeTheirRoundedMean) {
  // Substructure 0: 100, 300; substructure 1: 104, 500; substructure 2: 109, 302, 990.
  const std::vector<MergedBoundary> m = merge_boundaries({{100, 300}, {104, 500}, {109, 302, 990}}, 10, 1000);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].frame, 104);  // (100 + 104 + 109) / 3 = 104.33
  EXPECT_EQ(m[0].sources, 0b111);
  EXPECT_EQ(m[1].frame, 301);
  EXPECT_EQ(m[1].sources, 0b101);
  EXPECT_EQ(m[2].frame, 500);
  EXPECT_EQ(m[2].sources, 0b010);
  // 990 is within the gap of the stream's end and is dropped.
}

TEST(MergeBoundaries, AGroupTakesOnlyBoundariesNearItsFirst) {
  // 100, 108, 112: the group of 100 takes 108 (within 10) but not 112 (12 from the first);
  // 112 then starts a group whose mean is within the gap of 104 and is dropped.
  const std::vector<MergedBoundary> m = merge_boundaries({{100, 112}, {108}}, 10, 1000);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].frame, 104);
}

TEST(KcsOptions, ValidateNamesTheField) {
  KcsOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.threshold = 0;
  EXPECT_EQ(o.Validate(), "threshold = 0; violated: threshold > 0");
  o = {};
  o.window_s = -1;
  EXPECT_NE(o.Validate().find("window_s = -1"), std::string::npos);
  o = {};
  o.tie_tolerance = 1;
  EXPECT_EQ(o.Validate(), "tie_tolerance = 1; violated: 0 <= tie_tolerance < 1");
}

TEST(BodyHeight, IsTheRestPoseVerticalExtent) {
  // root at y = 100, shoulder at 150; everything else level: extent 50.
  EXPECT_DOUBLE_EQ(body_height(arm_skeleton()), 50.0);
}

}  // namespace
}  // namespace mv
