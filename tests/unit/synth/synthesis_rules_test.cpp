// Synthesis rules on designed vocabularies: where the paper stops, where synthesis goes on
// and why, sequences of behaviors, and root motion integrated from what the exemplars did.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <span>

#include "engine/skeleton/forward_kinematics.hpp"
#include "engine/synth/body_curves.hpp"
#include "engine/synth/synthesis.hpp"
#include "joints.hpp"

namespace mv {
namespace {

constexpr int kNormalized = 20;

// A primitive whose samples are its exemplars (one-hot Shepard weights), each given as
// kNormalized × dofs angles.
PrimitiveModule module_of(const std::vector<Eigen::MatrixXd>& exemplars, const std::vector<int>& segments,
                          double duration_s) {
  PrimitiveModule m;
  const Eigen::Index m_count = static_cast<Eigen::Index>(exemplars.size());
  const Eigen::Index dofs = exemplars.front().cols();
  m.exemplars = segments;
  m.exemplar_coordinates = Eigen::MatrixXd::Zero(m_count, 1);
  m.exemplar_vectors.resize(m_count, kNormalized * dofs);
  for (Eigen::Index e = 0; e < m_count; ++e) {
    for (int f = 0; f < kNormalized; ++f) {
      m.exemplar_vectors.row(e).segment(f * dofs, dofs) = exemplars[static_cast<std::size_t>(e)].row(f).cast<float>();
    }
  }
  m.sample_coordinates = Eigen::MatrixXd::Zero(m_count, 1);
  m.sample_weights = Eigen::MatrixXd::Identity(m_count, m_count);
  m.exemplar_durations_s = Eigen::VectorXd::Constant(m_count, duration_s);
  m.sample_durations_s = m.exemplar_durations_s;
  return m;
}

// One DOF going from `from` to `to` degrees (a sine bump on top when `swing` > 0).
Eigen::MatrixXd curve(double from, double to, double swing = 0.0) {
  Eigen::MatrixXd c(kNormalized, 1);
  for (int f = 0; f < kNormalized; ++f) {
    const double t = static_cast<double>(f) / (kNormalized - 1);
    c(f, 0) = from + (to - from) * t + swing * std::sin(2.0 * std::numbers::pi * t);
  }
  return c;
}

// Behaviors of one primitive each; counts(a, b) observed transitions, probabilities row-normalised.
Vocabulary vocabulary_of(std::vector<PrimitiveModule> modules, const Eigen::MatrixXi& counts) {
  Vocabulary v;
  v.primitive_count = static_cast<int>(modules.size());
  v.primitives = std::move(modules);
  v.transition_counts = counts;
  v.transitions = counts.cast<double>();
  for (Eigen::Index r = 0; r < counts.rows(); ++r) {
    const double total = v.transitions.row(r).sum();
    if (total > 0) v.transitions.row(r) /= total;
  }
  v.valid = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>::Ones(counts.rows(), counts.cols());
  for (int p = 0; p < v.primitive_count; ++p) {
    Behavior b;
    b.components = {p};
    v.behaviors.push_back(b);
  }
  v.behavior_count = v.primitive_count;
  return v;
}

SynthesisOptions options_for(int behavior, bool strict) {
  SynthesisOptions o;
  o.behaviors = {behavior};
  o.frames = 300;
  o.fps = 30.0;
  o.strict = strict;
  return o;
}

TEST(SynthesisRules, OneCyclicPrimitiveWithoutAnObservedRepeatLoopsToTheLength) {
  // Performed once, so no transition 0 -> 0 was observed; it ends where it starts.
  const Vocabulary v = vocabulary_of({module_of({curve(0, 0, 30)}, {0}, 1.0)}, Eigen::MatrixXi::Zero(1, 1));
  const Synthesis paper = synthesize(v, kNormalized, options_for(0, /*strict=*/true));
  EXPECT_EQ(paper.stop, SynthesisStop::no_candidates);
  EXPECT_EQ(paper.pieces.size(), 1u);
  EXPECT_EQ(paper.frames.rows(), 31);  // one second at 30 Hz

  const Synthesis looped = synthesize(v, kNormalized, options_for(0, /*strict=*/false));
  EXPECT_EQ(looped.stop, SynthesisStop::reached_length);
  EXPECT_EQ(looped.frames.rows(), 300);
  ASSERT_GT(looped.pieces.size(), 5u);
  for (std::size_t i = 1; i < looped.pieces.size(); ++i) EXPECT_EQ(looped.pieces[i].reason, PieceReason::loop) << i;
  EXPECT_EQ(looped.pieces.back().end_frame, 300);
}

// p0 rises 0 -> 40 (behavior 0), p1 falls from `fall_from` to 0 (behavior 1); p1 followed
// p0 once in the capture, and p0 followed p1 when `both_ways`.
Vocabulary rise_and_fall(double fall_from, bool both_ways) {
  Eigen::MatrixXi counts(2, 2);
  counts << 0, 1, both_ways ? 1 : 0, 0;
  return vocabulary_of({module_of({curve(0, 40)}, {0}, 0.5), module_of({curve(fall_from, 0)}, {1}, 0.5)}, counts);
}

TEST(SynthesisRules, ADeadEndGoesOnThroughALinkedBehaviorAndBack) {
  // Behavior 0 alone is a dead end: p0 ends far from its start.
  const Vocabulary v = rise_and_fall(40.0, true);
  const Synthesis paper = synthesize(v, kNormalized, options_for(0, true));
  EXPECT_EQ(paper.stop, SynthesisStop::no_candidates);
  EXPECT_EQ(paper.pieces.size(), 1u);

  const Synthesis on = synthesize(v, kNormalized, options_for(0, false));
  EXPECT_EQ(on.stop, SynthesisStop::reached_length);
  EXPECT_EQ(on.frames.rows(), 300);
  ASSERT_GT(on.pieces.size(), 3u);
  for (std::size_t i = 1; i < on.pieces.size(); ++i) {
    const SynthesisPiece& p = on.pieces[i];
    if (i % 2 == 1) {
      EXPECT_EQ(p.primitive, 1);
      EXPECT_EQ(p.behavior, 1);
      EXPECT_EQ(p.reason, PieceReason::linked_behavior);
    } else {
      // Back into the behavior asked for, by the transition that was observed.
      EXPECT_EQ(p.primitive, 0);
      EXPECT_EQ(p.behavior, 0);
      EXPECT_EQ(p.reason, PieceReason::transition);
      EXPECT_DOUBLE_EQ(p.transition_probability, 1.0);
    }
    EXPECT_LE(p.seam_hop_deg, 5.0);
  }
}

TEST(SynthesisRules, NothingWithinTheHopStopsShortAndSaysWhere) {
  // p1 starts 90 degrees from where p0 ends: nothing anywhere lies within the threshold.
  const Vocabulary v = rise_and_fall(130.0, false);
  const Synthesis s = synthesize(v, kNormalized, options_for(0, false));
  EXPECT_EQ(s.stop, SynthesisStop::no_candidates);
  EXPECT_LT(s.frames.rows(), 300);
  EXPECT_EQ(s.pieces.back().end_frame, s.frames.rows());
}

TEST(SynthesisRules, ASequencePlaysItsBehaviorsInOrderWithTheFramesSplit) {
  Eigen::MatrixXi counts(2, 2);
  counts << 1, 1, 1, 1;
  const Vocabulary v =
      vocabulary_of({module_of({curve(0, 0, 20)}, {0}, 0.5), module_of({curve(0, 0, -20)}, {1}, 0.5)}, counts);
  SynthesisOptions o = options_for(0, false);
  o.behaviors = {1, 0};
  o.frames = 120;
  const Synthesis s = synthesize(v, kNormalized, o);
  EXPECT_EQ(s.behaviors, (std::vector<int>{1, 0}));
  EXPECT_EQ(s.frames.rows(), 120);
  int switches = 0;
  for (std::size_t i = 0; i < s.pieces.size(); ++i) {
    const SynthesisPiece& p = s.pieces[i];
    const bool second_half = p.start_frame >= 60;
    EXPECT_EQ(p.behavior, second_half ? 0 : 1) << "piece " << i << " from frame " << p.start_frame;
    if (p.reason == PieceReason::next_behavior) {
      ++switches;
      EXPECT_GE(p.start_frame, 60);
      EXPECT_LT(p.start_frame, 60 + 16);  // within one piece of the split
    }
  }
  EXPECT_EQ(switches, 1);
  o.frames_each = 50;
  EXPECT_EQ(synthesize(v, kNormalized, o).frames.rows(), 100);
}

// A figure whose root travels at `speed` units/s along its heading, which turns at
// `turn_deg_s`, one arm swinging a full cycle every half second; 4 s at 120 Hz.
Motion travelling(double speed, double turn_deg_s) {
  Motion m;
  test::add_joint(m.skeleton, "hips", -1, Eigen::Vector3d::Zero(), test::kRootChannels);
  const int arm = test::add_joint(m.skeleton, "arm", 0, Eigen::Vector3d(0, 1, 0), test::kZxy);
  m.skeleton.joints[static_cast<std::size_t>(arm)].end_site = Eigen::Vector3d(0, 1, 0);
  m.frame_time_s = 1.0 / 120.0;
  const int n = 480;
  m.frames = FrameMatrix::Zero(n, 9);
  double x = 0, z = 0;
  for (int f = 0; f < n; ++f) {
    const double t = f * m.frame_time_s;
    const double heading = turn_deg_s * t * std::numbers::pi / 180.0;
    m.frames(f, 0) = static_cast<float>(x);
    m.frames(f, 1) = 10.0f;
    m.frames(f, 2) = static_cast<float>(z);
    m.frames(f, 4) = static_cast<float>(turn_deg_s * t);                               // heading (Y)
    m.frames(f, 5) = 3.0f;                                                             // a slight lean
    m.frames(f, 6) = static_cast<float>(40.0 * std::sin(4.0 * std::numbers::pi * t));  // arm swing
    x += speed * std::sin(heading) * m.frame_time_s;
    z += speed * std::cos(heading) * m.frame_time_s;
  }
  return m;
}

// One primitive of every half-second segment, the arm's channels as DOFs, played with the
// whole body.
struct Played {
  Motion source;
  Synthesis synthesis;
  FrameMatrix frames;
};

Played synthesise_travelling(double speed, double turn_deg_s) {
  Played p;
  p.source = travelling(speed, turn_deg_s);
  std::vector<Segment> segments;
  std::vector<Eigen::MatrixXd> exemplars;
  std::vector<int> indices;
  const std::vector<int> arm_columns = {6, 7, 8};
  for (int s = 0; s + 60 < p.source.frame_count(); s += 60) {
    segments.push_back({s, s + 60, 0});
    indices.push_back(static_cast<int>(indices.size()));
  }
  Eigen::MatrixXd arm(p.source.frame_count(), 3);
  for (int c = 0; c < 3; ++c) arm.col(c) = p.source.frames.col(arm_columns[static_cast<std::size_t>(c)]).cast<double>();
  const Eigen::MatrixXf vectors = normalize_segments(arm, segments, kNormalized);
  for (Eigen::Index s = 0; s < vectors.rows(); ++s) {
    Eigen::MatrixXd e(kNormalized, 3);
    for (int f = 0; f < kNormalized; ++f) e.row(f) = vectors.row(s).segment(3 * f, 3).cast<double>();
    exemplars.push_back(e);
  }
  const Vocabulary v = vocabulary_of({module_of(exemplars, indices, 0.5)}, Eigen::MatrixXi::Ones(1, 1));
  SynthesisBody body;
  body.layout = body_layout(p.source.skeleton);
  body.segments = segment_body_curves(body_curves(p.source, body.layout), body.layout, segments, kNormalized);
  SynthesisOptions o = options_for(0, false);
  o.frames = 301;  // 10 s at 30 Hz
  o.blend_frames = 4;
  p.synthesis = synthesize(v, kNormalized, o, &body);
  p.frames = play_body_curves(p.source.skeleton, body.layout, p.synthesis.body_frames, o.fps);
  return p;
}

TEST(SynthesisRules, AStraightWalkMovesAtTheSourcesSpeed) {
  const Played p = synthesise_travelling(1.5, 0.0);
  ASSERT_EQ(p.frames.rows(), 301);
  double path = 0.0;
  for (Eigen::Index f = 1; f < p.frames.rows(); ++f) {
    path += std::hypot(p.frames(f, 0) - p.frames(f - 1, 0), p.frames(f, 2) - p.frames(f - 1, 2));
  }
  EXPECT_NEAR(path / 10.0, 1.5, 0.15);         // units per second, within 10 %
  EXPECT_NEAR(p.frames(150, 1), 10.0f, 1e-4);  // height as captured
}

TEST(SynthesisRules, ATurnTurnsAsFastAsTheSourceAndStaysUpright) {
  const Played p = synthesise_travelling(1.0, 30.0);
  ASSERT_EQ(p.frames.rows(), 301);
  Motion played = p.source;
  played.frames = p.frames;
  played.frame_time_s = 1.0 / 30.0;
  double heading = 0.0, previous = 0.0;
  for (Eigen::Index f = 0; f < p.frames.rows(); ++f) {
    const std::span<const float> row(p.frames.row(f).data(), 9);
    const Eigen::Matrix3d r = local_rotation(played.skeleton.joints[0], row);
    const double raw = std::atan2(r(0, 2), r(2, 2));
    if (f > 0) heading += std::remainder(raw - previous, 2.0 * std::numbers::pi);
    previous = raw;
    // Tilted as the source (3 degrees about X), however far it has turned.
    const Eigen::Vector3d up = r.transpose() * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(std::acos(std::clamp(up.y(), -1.0, 1.0)) * 180.0 / std::numbers::pi, 3.0, 0.05) << "frame " << f;
  }
  EXPECT_NEAR(heading * 180.0 / std::numbers::pi, 300.0, 30.0);  // 30 degrees/s for 10 s, within 10 %
}

}  // namespace
}  // namespace mv
