// The whole derivation on real labelled capture (CMU 86_01, walk/jump/punch/kick) with the
// reference parameters of method-notes, compared with its reference readings.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "cmu_86_01.hpp"
#include "engine/eval/clustering_metrics.hpp"
#include "engine/eval/frame_labels.hpp"
#include "engine/segment/segmentation.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/config/config.hpp"
#include "io/config/profiles.hpp"

namespace mv {
namespace {

struct Derived {
  SessionSegmentation segmentation;
  Vocabulary vocabulary;
  int frames = 0;
};

const Derived& derived_86_01() {
  static const Derived d = [] {
    Derived out;
    const Motion m = test::take_86_01();
    out.frames = m.frame_count();
    out.segmentation =
        segment_session(std::vector<Motion>{m}, resolve_profile(m.skeleton, io::builtin_profiles()), SegmentOptions{});
    const StreamSegmentation& s = out.segmentation.streams[0];
    SegmentSet set;
    set.vectors = s.normalized;
    set.stream_of.assign(s.segments.size(), 0);
    for (const Segment& seg : s.segments) set.durations_s.push_back(seg.length() * m.frame_time_s);
    out.vocabulary = derive_vocabulary(set, VocabularyOptions{});
    return out;
  }();
  return d;
}

std::vector<int> frame_ids(const Derived& d, const std::vector<int>& segment_label) {
  std::vector<LabelledRange> ranges;
  const auto& segs = d.segmentation.streams[0].segments;
  for (std::size_t i = 0; i < segs.size(); ++i) ranges.push_back({segs[i].start, segs[i].end, segment_label[i]});
  return frame_labels(ranges, d.frames);
}

TEST(Vocabulary86_01, ReproducesTheReferenceReading) {
  const Derived& d = derived_86_01();
  const Vocabulary& v = d.vocabulary;
  const std::vector<LabelledRange> actions = test::actions_86_01();
  const std::vector<int> action_of_frame = frame_labels(actions, d.frames);
  const LabelledPairs behaviors = labelled_pairs(action_of_frame, frame_ids(d, v.behavior_of));
  const ClusteringAgreement behavior_agreement = compare_clusterings(behaviors.reference, behaviors.clusters);
  // Primitive purity at segment level: each segment takes its majority action.
  std::vector<FrameRange> segs;
  for (const Segment& s : d.segmentation.streams[0].segments) segs.push_back({s.start, s.end});
  const std::vector<int> segment_action = majority_labels(segs, actions);
  const ClusteringAgreement primitive_agreement = compare_clusterings(segment_action, v.primitive_of);
  std::printf(
      "[ 86_01 ] segments %zu | CTN pairs %ld / %ld | sep %.3f / %.3f | primitives %d (%d singletons) | "
      "behaviors %d (%d singletons)\n",
      segs.size(), static_cast<long>(v.primitive_summary.ctn_pairs), static_cast<long>(v.behavior_summary.ctn_pairs),
      v.primitive_clustering.separation_used, v.behavior_clustering.separation_used, v.primitive_count,
      v.primitive_clustering.singleton_count(), v.behavior_count, v.behavior_clustering.singleton_count());
  std::printf("[ 86_01 ] primitive purity %.3f (chance %.3f) | behaviors vs actions frame NMI %.3f ARI %.3f\n",
              primitive_agreement.purity, primitive_agreement.chance_purity,
              behavior_agreement.normalized_mutual_information, behavior_agreement.adjusted_rand_index);
  // Reference (method-notes): 52 segments, 215/44 CTN pairs, 17 primitives (11 singletons),
  // 8 behaviors (2 singletons), purity 0.96 (chance 0.62), NMI 0.744, ARI 0.773.
  EXPECT_EQ(segs.size(), 52u);
  EXPECT_NEAR(static_cast<double>(v.primitive_summary.ctn_pairs), 215.0, 215 * 0.05);
  EXPECT_NEAR(static_cast<double>(v.behavior_summary.ctn_pairs), 44.0, 44 * 0.1);
  EXPECT_NEAR(v.primitive_clustering.separation_used, 2.927, 0.01);
  EXPECT_NEAR(v.behavior_clustering.separation_used, 0.789, 0.01);
  EXPECT_GE(v.primitive_count, 15);
  EXPECT_LE(v.primitive_count, 20);
  EXPECT_GE(v.behavior_count, 6);
  EXPECT_LE(v.behavior_count, 10);
  EXPECT_NEAR(primitive_agreement.purity, 0.96, 0.03);
  EXPECT_NEAR(behavior_agreement.normalized_mutual_information, 0.744, 0.02);
  EXPECT_NEAR(behavior_agreement.adjusted_rand_index, 0.773, 0.02);
}

TEST(Vocabulary86_01, Invariants) {
  const Vocabulary& v = derived_86_01().vocabulary;
  // Every segment in exactly one primitive, and every primitive's exemplars are its segments.
  std::vector<int> seen(v.primitive_of.size(), 0);
  for (int p = 0; p < v.primitive_count; ++p) {
    for (int s : v.primitives[p].exemplars) {
      ++seen[s];
      EXPECT_EQ(v.primitive_of[s], p);
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  // Transition rows sum to 1 where the primitive has successors.
  for (int p = 0; p < v.primitive_count; ++p) {
    const double row = v.transitions.row(p).sum();
    if (v.transition_counts.row(p).sum() > 0)
      EXPECT_NEAR(row, 1.0, 1e-12);
    else
      EXPECT_EQ(row, 0.0);
  }
  // Interpolation exact at exemplars; samples (mixed from the exemplars on demand) inside
  // the exemplars' per-DOF range.
  int samples = 0, exact = 0;
  for (const PrimitiveModule& m : v.primitives) {
    const ShepardInterpolator shepard(m.exemplar_coordinates, m.exemplar_vectors, VocabularyOptions{}.sampling.shepard);
    for (Eigen::Index e = 0; e < m.exemplar_coordinates.rows(); ++e) {
      exact += shepard.interpolate(m.exemplar_coordinates.row(e).transpose()) == m.exemplar_vectors.row(e).transpose();
    }
    const Eigen::RowVectorXf low = m.exemplar_vectors.colwise().minCoeff();
    const Eigen::RowVectorXf high = m.exemplar_vectors.colwise().maxCoeff();
    for (int s = 0; s < m.sample_count(); ++s, ++samples) {
      const Eigen::RowVectorXf sample = sample_trajectory(m, s).transpose();
      EXPECT_TRUE(((sample.array() >= low.array() - 1e-3f) && (sample.array() <= high.array() + 1e-3f)).all());
    }
  }
  EXPECT_EQ(exact, static_cast<int>(v.primitive_of.size()));
  std::printf(
      "[ 86_01 ] %zu segments in %d primitives, %d exact at their exemplar; %d samples inside their exemplars' range\n",
      v.primitive_of.size(), v.primitive_count, exact, samples);
  // Every behavior's components are the primitives of its segments.
  for (const Behavior& b : v.behaviors) {
    for (int s : b.segments)
      EXPECT_TRUE(std::binary_search(b.components.begin(), b.components.end(), v.primitive_of[s]));
  }
}

/// 86_01 at 120 Hz / step and `options`, against the action labels: behaviors per frame
/// and the segments' majority action.
struct Reading {
  Vocabulary vocabulary;
  ClusteringAgreement behaviors;
  ClusteringAgreement primitives;
  std::vector<int> behavior_of_frame;    // at the take's rate
  std::vector<std::int64_t> boundaries;  // segment starts, at the take's rate
};

Reading read_86_01(int step, const VocabularyOptions& options, const SegmentOptions& segment_options = {}) {
  const Motion m = test::take_86_01(step);
  const Eigen::Index frames = m.frames.rows();
  const SessionSegmentation segmentation =
      segment_session(std::vector<Motion>{m}, resolve_profile(m.skeleton, io::builtin_profiles()), segment_options);
  const StreamSegmentation& stream = segmentation.streams[0];
  SegmentSet set;
  set.vectors = stream.normalized;
  set.stream_of.assign(stream.segments.size(), 0);
  for (const Segment& seg : stream.segments) set.durations_s.push_back(seg.length() * m.frame_time_s);
  Reading r;
  r.vocabulary = derive_vocabulary(set, options);
  const std::vector<LabelledRange> actions = test::actions_86_01(step);
  const std::vector<int> action_of_frame = frame_labels(actions, frames);
  std::vector<LabelledRange> behaviors;
  std::vector<FrameRange> segments;
  for (size_t i = 0; i < stream.segments.size(); ++i) {
    behaviors.push_back({stream.segments[i].start, stream.segments[i].end, r.vocabulary.behavior_of[i]});
    segments.push_back({stream.segments[i].start, stream.segments[i].end});
    r.boundaries.push_back(stream.segments[i].start);
  }
  r.behavior_of_frame = frame_labels(behaviors, frames);
  const LabelledPairs pairs = labelled_pairs(action_of_frame, r.behavior_of_frame);
  r.behaviors = compare_clusterings(pairs.reference, pairs.clusters);
  r.primitives = compare_clusterings(majority_labels(segments, actions), r.vocabulary.primitive_of);
  return r;
}

/// 86_01 at 120 Hz against 30 Hz: behaviors per 30 Hz frame (120 Hz frame 4i stands for
/// 30 Hz frame i), and the 30 Hz boundaries within one 30 Hz frame of a 120 Hz one.
struct RateAgreement {
  ClusteringAgreement behaviors;
  int matched_boundaries = 0;
};

RateAgreement compare_rates(const Reading& at_120, const Reading& at_30) {
  RateAgreement out;
  std::vector<int> sampled;
  for (size_t f = 0; f < at_30.behavior_of_frame.size(); ++f) sampled.push_back(at_120.behavior_of_frame[4 * f]);
  const LabelledPairs pairs = labelled_pairs(sampled, at_30.behavior_of_frame);
  out.behaviors = compare_clusterings(pairs.reference, pairs.clusters);
  for (const std::int64_t b : at_30.boundaries) {
    std::int64_t nearest = std::numeric_limits<std::int64_t>::max();
    for (const std::int64_t a : at_120.boundaries) nearest = std::min(nearest, std::abs(a - 4 * b));
    out.matched_boundaries += nearest <= 4;
  }
  return out;
}

// Issue #12's check: label-free selection (derive.auto) reaches the tuned reading (NMI 0.744,
// ARI 0.773, the best of ~37,000 settings on this take) within 0.05, at 120 Hz and at 30 Hz.
TEST(Vocabulary86_01, AutoReachesTheTunedReadingAtBothFrameRates) {
  VocabularyOptions automatic;
  automatic.auto_select = true;
  automatic.sampling.samples = 3;
  std::vector<Reading> readings;
  for (const int step : {1, 4}) {
    readings.push_back(read_86_01(step, automatic));
    const Reading& r = readings.back();
    const Vocabulary& v = r.vocabulary;
    std::printf(
        "[ 86_01 auto, %d Hz ] primitives k %d dims %d sep %.4f -> %d (%d singletons), purity %.3f (chance "
        "%.3f) | behaviors k %d dims %d sep %.4f -> %d (%d singletons) | behaviors vs actions NMI %.3f ARI %.3f\n",
        120 / step, v.primitive_k, v.primitive_dims, v.primitive_separation, v.primitive_count,
        v.primitive_clustering.singleton_count(), r.primitives.purity, r.primitives.chance_purity, v.behavior_k,
        v.behavior_dims, v.behavior_separation, v.behavior_count, v.behavior_clustering.singleton_count(),
        r.behaviors.normalized_mutual_information, r.behaviors.adjusted_rand_index);
    EXPECT_GE(r.behaviors.normalized_mutual_information, 0.744 - 0.05) << step;
    EXPECT_GE(r.behaviors.adjusted_rand_index, 0.773 - 0.05) << step;
    EXPECT_GT(r.primitives.purity, r.primitives.chance_purity + 0.2) << step;
  }
  // The two rates' behaviors per 30 Hz frame (120 Hz frame 4i stands for 30 Hz frame i):
  // measured 0.891 (the defaults: 0.675, FrameRate); issue #12's target is 0.9. The 4 KCS
  // boundaries that differ between the rates (FrameRate) are the rest.
  const ClusteringAgreement rates = compare_rates(readings[0], readings[1]).behaviors;
  std::printf("[ 86_01 auto ] 120 Hz against 30 Hz behaviors per frame: ARI %.3f NMI %.3f\n", rates.adjusted_rand_index,
              rates.normalized_mutual_information);
  EXPECT_GE(rates.adjusted_rand_index, 0.85);
}

// Issue #12's whole frame-rate check, under the shipped label-free config (configs/auto.yaml:
// derive.auto and the KCS tie tolerance): the same boundaries within one 30 Hz frame, the two
// rates' behaviors per frame at ARI >= 0.9, and both readings within 0.05 of the tuned one.
TEST(Vocabulary86_01, AutoConfigMeetsTheFrameRateCheck) {
  const io::Config config = io::load_config(std::string(MV_CONFIGS_DIR) + "/auto.yaml");
  ASSERT_TRUE(config.derive.auto_select);
  VocabularyOptions options = config.derive;
  options.sampling.samples = 3;
  const Reading at_120 = read_86_01(1, options, config.segment.options);
  const Reading at_30 = read_86_01(4, options, config.segment.options);
  const RateAgreement rates = compare_rates(at_120, at_30);
  std::printf(
      "[ 86_01 configs/auto.yaml ] 120 Hz: %zu segments, %d primitives, %d behaviors, NMI %.3f ARI %.3f | "
      "30 Hz: %zu segments, %d primitives, %d behaviors, NMI %.3f ARI %.3f | boundaries matched %d of %zu | "
      "rates ARI %.3f\n",
      at_120.boundaries.size(), at_120.vocabulary.primitive_count, at_120.vocabulary.behavior_count,
      at_120.behaviors.normalized_mutual_information, at_120.behaviors.adjusted_rand_index, at_30.boundaries.size(),
      at_30.vocabulary.primitive_count, at_30.vocabulary.behavior_count, at_30.behaviors.normalized_mutual_information,
      at_30.behaviors.adjusted_rand_index, rates.matched_boundaries, at_30.boundaries.size(),
      rates.behaviors.adjusted_rand_index);
  EXPECT_EQ(static_cast<size_t>(rates.matched_boundaries), at_30.boundaries.size());
  EXPECT_EQ(at_120.boundaries.size(), at_30.boundaries.size());
  EXPECT_GE(rates.behaviors.adjusted_rand_index, 0.9);
  for (const Reading* r : {&at_120, &at_30}) {
    EXPECT_GE(r->behaviors.normalized_mutual_information, 0.744 - 0.05);
    EXPECT_GE(r->behaviors.adjusted_rand_index, 0.773 - 0.05);
  }
}

// Behaviors as communities of the primitive transition graph (derive.behavior_grouping:
// transitions) on the label-free config's primitives: above the tuned reference reading
// (0.744 / 0.773, the best of ~37,000 settings of the paper's second pass) at both rates,
// with 4 behaviors for the take's 4 actions. The two rates agree less than with the second
// pass (measured 0.856 against 0.905; the frame-rate check's 0.9 is not met), because the
// communities follow the primitives, which differ more between the rates than the
// behaviors of the second pass do.
TEST(Vocabulary86_01, TransitionBehaviorsBeatTheTunedReadingAtBothRates) {
  const io::Config config = io::load_config(std::string(MV_CONFIGS_DIR) + "/auto.yaml");
  VocabularyOptions options = config.derive;
  options.behavior_grouping = BehaviorGrouping::transitions;
  options.sampling.samples = 3;
  const Reading at_120 = read_86_01(1, options, config.segment.options);
  const Reading at_30 = read_86_01(4, options, config.segment.options);
  const RateAgreement rates = compare_rates(at_120, at_30);
  for (const Reading* r : {&at_120, &at_30}) {
    std::printf("[ 86_01 transitions, %s ] %d primitives, %d behaviors, NMI %.3f ARI %.3f\n",
                r == &at_120 ? "120 Hz" : "30 Hz", r->vocabulary.primitive_count, r->vocabulary.behavior_count,
                r->behaviors.normalized_mutual_information, r->behaviors.adjusted_rand_index);
    EXPECT_GE(r->behaviors.normalized_mutual_information, 0.744);
    EXPECT_GE(r->behaviors.adjusted_rand_index, 0.773);
  }
  std::printf("[ 86_01 transitions ] rates ARI %.3f\n", rates.behaviors.adjusted_rand_index);
  EXPECT_GE(rates.behaviors.adjusted_rand_index, 0.8);
}

// Analysis behind docs/results.md's robustness figures for auto (disabled; run with
// --gtest_also_run_disabled_tests): 86_01 at both rates under variants of the selection's
// options and of the KCS tie tolerance, each reading against the actions and the two rates'
// agreement.
TEST(Vocabulary86_01, DISABLED_AutoRobustness) {
  struct Variant {
    std::string name;
    VocabularyOptions options;
    SegmentOptions segment;
  };
  std::vector<Variant> variants;
  const auto automatic = [] {
    VocabularyOptions o;
    o.auto_select = true;
    o.sampling.samples = 1;
    return o;
  };
  variants.push_back({"as shipped", automatic(), {}});
  for (const auto& [weight, copies] : {std::pair{1.0, 4}, std::pair{1.0, 8}, std::pair{3.0, 8}}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      char name[96];
      std::snprintf(name, sizeof name, "stability weight %g, %d copies, noise seed %d", weight, copies,
                    static_cast<int>(seed));
      Variant v{name, automatic(), {}};
      v.options.auto_options.stability_weight = weight;
      v.options.auto_options.perturbed_copies = copies;
      v.options.auto_options.seed = seed;
      variants.push_back(v);
    }
  }
  Variant one_dim{"min_behavior_dims 1", automatic(), {}};
  one_dim.options.auto_options.min_behavior_dims = 1;
  variants.push_back(one_dim);
  Variant wide{"separations 0.004-1.0 in 36 steps", automatic(), {}};
  wide.options.auto_options.max_separation = 1.0;
  wide.options.auto_options.separation_steps = 36;
  variants.push_back(wide);
  for (const double tie : {0.002, 0.005}) {
    Variant v{"KCS tie_tolerance " + std::to_string(tie), automatic(), {}};
    v.segment.kcs.tie_tolerance = tie;
    variants.push_back(v);
  }
  for (const Variant& v : variants) {
    const Reading a = read_86_01(1, v.options, v.segment), b = read_86_01(4, v.options, v.segment);
    const RateAgreement rates = compare_rates(a, b);
    std::printf(
        "[ %s ] 120 Hz: %d behaviors, NMI %.3f ARI %.3f | 30 Hz: %d behaviors, NMI %.3f ARI %.3f | rates: ARI "
        "%.3f, %d of %zu boundaries\n",
        v.name.c_str(), a.vocabulary.behavior_count, a.behaviors.normalized_mutual_information,
        a.behaviors.adjusted_rand_index, b.vocabulary.behavior_count, b.behaviors.normalized_mutual_information,
        b.behaviors.adjusted_rand_index, rates.behaviors.adjusted_rand_index, rates.matched_boundaries,
        b.boundaries.size());
  }
}

}  // namespace
}  // namespace mv
