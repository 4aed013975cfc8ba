// Synthesis from the vocabulary derived on real capture (CMU 86_01).

#include "engine/synth/synthesis.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/segment/segmentation.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/motion_file.hpp"

namespace mv {
namespace {

struct Fixture {
  Motion motion;
  SessionSegmentation segmentation;
  Vocabulary vocabulary;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    out.motion = io::read_motion_file(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc");
    out.segmentation = segment_session(std::vector<Motion>{out.motion},
                                       resolve_profile(out.motion.skeleton, io::builtin_profiles()), SegmentOptions{});
    const StreamSegmentation& s = out.segmentation.streams[0];
    SegmentSet set;
    set.vectors = s.normalized;
    set.stream_of.assign(s.segments.size(), 0);
    for (const Segment& seg : s.segments) set.durations_s.push_back(seg.length() * out.motion.frame_time_s);
    VocabularyOptions options;
    options.sampling.samples = 60;
    out.vocabulary = derive_vocabulary(set, options);
    return out;
  }();
  return f;
}

// Behaviors with at least one valid, observed transition between components: they can grow.
std::vector<int> behaviors_with_transitions(const Vocabulary& v) {
  std::vector<int> out;
  for (std::size_t b = 0; b < v.behaviors.size(); ++b) {
    const std::vector<int>& c = v.behaviors[b].components;
    const bool grows = std::any_of(c.begin(), c.end(), [&](int x) {
      return std::any_of(c.begin(), c.end(), [&](int y) { return v.transitions(x, y) > 0 && v.valid(x, y); });
    });
    if (grows) out.push_back(static_cast<int>(b));
  }
  return out;
}

TEST(Synthesis, SeamsRespectTheHopAndStepsFollowTransitions) {
  const Vocabulary& v = fixture().vocabulary;
  const std::vector<int> growing = behaviors_with_transitions(v);
  ASSERT_FALSE(growing.empty());
  for (int b = 0; b < static_cast<int>(v.behaviors.size()); ++b) {
    SynthesisOptions o;
    o.behaviors = {b};
    o.frames = 500;
    o.seed = 7 + b;
    const Synthesis s = synthesize(v, 100, o);
    ASSERT_FALSE(s.pieces.empty());
    const std::vector<int>& components = v.behaviors[b].components;
    for (std::size_t i = 0; i < s.pieces.size(); ++i) {
      const SynthesisPiece& p = s.pieces[i];
      EXPECT_TRUE(std::binary_search(components.begin(), components.end(), p.primitive));
      if (i == 0) continue;
      const SynthesisPiece& q = s.pieces[i - 1];
      EXPECT_GT(v.transitions(q.primitive, p.primitive), 0.0) << "behavior " << b << " step " << i;
      const double hop = hop_distance(sample_trajectory(v.primitives[q.primitive], q.sample),
                                      sample_trajectory(v.primitives[p.primitive], p.sample), 100);
      EXPECT_LE(hop, o.hop.threshold_deg);
      EXPECT_EQ(p.start_frame, q.end_frame);
    }
    if (s.stop == SynthesisStop::reached_length) {
      EXPECT_EQ(s.frames.rows(), 500);
    } else {
      EXPECT_LT(s.frames.rows(), 500);
    }
    EXPECT_EQ(s.pieces.back().end_frame, s.frames.rows());
  }
  // A behavior with valid transitions grows past its first piece.
  SynthesisOptions o;
  o.behaviors = {growing.front()};
  EXPECT_GT(synthesize(v, 100, o).pieces.size(), 1u);
}

TEST(Synthesis, SameSeedSameMotionOtherSeedOtherMotion) {
  const Vocabulary& v = fixture().vocabulary;
  SynthesisOptions o;
  o.behaviors = {behaviors_with_transitions(v).front()};
  o.seed = 99;
  const Synthesis a = synthesize(v, 100, o);
  const Synthesis b = synthesize(v, 100, o);
  EXPECT_TRUE(a.frames == b.frames);
  o.seed = 100;
  const Synthesis c = synthesize(v, 100, o);
  EXPECT_FALSE(a.frames.rows() == c.frames.rows() && a.frames == c.frames);
}

TEST(Synthesis, BlendingRemovesTheSeamOffsetGradually) {
  const Vocabulary& v = fixture().vocabulary;
  SynthesisOptions o;
  o.behaviors = {behaviors_with_transitions(v).front()};
  o.seed = 3;
  const Synthesis plain = synthesize(v, 100, o);
  o.blend_frames = 4;
  const Synthesis blended = synthesize(v, 100, o);
  ASSERT_EQ(plain.pieces.size(), blended.pieces.size());  // blending does not change the draw
  ASSERT_GT(plain.pieces.size(), 1u);
  const int seam = plain.pieces[1].start_frame;
  const double jump_plain = (plain.frames.row(seam) - plain.frames.row(seam - 1)).norm();
  const double jump_blended = (blended.frames.row(seam) - blended.frames.row(seam - 1)).norm();
  EXPECT_LE(jump_blended, jump_plain + 1e-9);
  EXPECT_TRUE(plain.frames.topRows(seam) == blended.frames.topRows(seam));
}

TEST(Synthesis, RejectsBadRequests) {
  const Vocabulary& v = fixture().vocabulary;
  SynthesisOptions o;
  o.behaviors = {static_cast<int>(v.behaviors.size())};
  EXPECT_THROW(synthesize(v, 100, o), std::invalid_argument);
  o = {};
  o.frames = 0;
  EXPECT_THROW(synthesize(v, 100, o), std::invalid_argument);
}

}  // namespace
}  // namespace mv
