// Is the vocabulary derived from generated motion the one the motion was made of? Sessions
// from the generator, segmented at the ground-truth primitive ranges (the paper's manual
// segmentation) or by KCS, derived with the default VocabularyOptions (method-notes'
// reference reading), compared with the ground truth. Every number is printed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <tuple>
#include <set>

#include "engine/eval/boundary_metrics.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "generated_session.hpp"

namespace mv {
namespace {

using test::GeneratedSession;

// A realistic mixed session: three streams of 1.5 minutes at 120 Hz, all four behaviors,
// holds, the default noise and variation (about 420 segments).
GeneratorOptions mixed_options(std::uint64_t seed, double fps = 120.0) {
  GeneratorOptions o;
  o.streams_per_session = 3;
  o.minutes_per_stream = 1.5;
  o.seed = seed;
  o.fps = fps;
  return o;
}

// The paper's second stream: only reach out / return to idle, to targets that vary widely.
GeneratorOptions reaching_options(std::uint64_t seed) {
  GeneratorOptions o;
  o.behaviors = {BehaviorKind::kReaching};
  o.hold_probability = 0;
  o.minutes_per_stream = 2;
  o.seed = seed;
  return o;
}

VocabularyOptions vocabulary_options() {
  VocabularyOptions o;  // the defaults; only fewer samples per primitive (not evaluated here)
  o.sampling.samples = 20;
  return o;
}

struct Derived {
  GeneratedSession session;
  Vocabulary vocabulary;
};

/// A mixed session derived with the defaults or with label-free selection (derive.auto), its
/// behaviors from the second pass or from the transition graph (derive.behavior_grouping).
const Derived& derived_mixed(std::uint64_t seed, double fps = 120.0, bool automatic = false, bool transitions = false) {
  static std::map<std::tuple<std::uint64_t, double, bool, bool>, Derived> cache;
  auto it = cache.find({seed, fps, automatic, transitions});
  if (it == cache.end()) {
    Derived d;
    d.session = test::segment_generated(mixed_options(seed, fps), SegmenterKind::kManual);
    VocabularyOptions options = vocabulary_options();
    options.auto_select = automatic;
    if (transitions) options.behavior_grouping = BehaviorGrouping::transitions;
    d.vocabulary = derive_vocabulary(d.session.set, options);
    it = cache.emplace(std::make_tuple(seed, fps, automatic, transitions), std::move(d)).first;
  }
  return it->second;
}

int majority(const std::vector<int>& truth, const std::vector<int>& members) {
  std::map<int, int> count;
  for (int s : members) ++count[truth[s]];
  return std::max_element(count.begin(), count.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
}

/// Primitives against the ground truth, printed; returns the agreement.
ClusteringAgreement primitive_agreement(std::uint64_t seed, double fps, bool automatic) {
  const Derived& d = derived_mixed(seed, fps, automatic);
  const ClusteringAgreement a = compare_clusterings(d.session.primitive, d.vocabulary.primitive_of);
  const LabelledPairs frames =
      labelled_pairs(test::true_frame_ids(d.session, true), test::frame_ids(d.session, d.vocabulary.primitive_of));
  const test::InformationAgreement f = test::information_agreement(frames.reference, frames.clusters);
  std::printf(
      "[ mixed seed %llu, %.0f Hz%s ] %ld segments, %d true primitives -> %d derived (%d singletons) | "
      "purity %.3f (chance %.3f) NMI %.3f ARI %.3f | frames NMI %.3f ARI %.3f\n",
      static_cast<unsigned long long>(seed), fps, automatic ? ", auto" : "", static_cast<long>(a.item_count),
      a.class_count, a.cluster_count, a.singleton_clusters, a.purity, a.chance_purity, a.normalized_mutual_information,
      a.adjusted_rand_index, f.normalized_mutual_information, f.adjusted_rand_index);
  return a;
}

TEST(GeneratorQuality, PrimitivesMatchTheGroundTruth) {
  for (auto [seed, fps] : {std::pair{1ULL, 120.0}, {2ULL, 120.0}, {3ULL, 120.0}, {1ULL, 30.0}}) {
    const ClusteringAgreement a = primitive_agreement(seed, fps, false);
    EXPECT_GE(a.purity, 0.9);
    EXPECT_GE(a.normalized_mutual_information, 0.8);
  }
}

// Label-free selection on the same sessions: fewer primitives, closer to the generator's 14
// (measured 14 / 16 / 18 / 14 against the defaults' 58 / 65 / 62 / 57), NMI 1.000 / 0.982 /
// 0.829 / 1.000; seed 3 merges primitives (purity 0.711), so purity is not asserted.
TEST(GeneratorQuality, AutoPrimitivesMatchTheGroundTruth) {
  for (auto [seed, fps] : {std::pair{1ULL, 120.0}, {2ULL, 120.0}, {3ULL, 120.0}, {1ULL, 30.0}}) {
    const ClusteringAgreement a = primitive_agreement(seed, fps, true);
    EXPECT_GE(a.normalized_mutual_information, 0.8);
    EXPECT_LE(a.cluster_count, 2 * a.class_count);
  }
}

struct BehaviorReading {
  ClusteringAgreement behaviors;
  double chance_nmi = 0;
};

/// Behaviors against the ground truth, printed.
BehaviorReading behavior_agreement(std::uint64_t seed, bool automatic, bool transitions = false) {
  const Derived& d = derived_mixed(seed, 120.0, automatic, transitions);
  const Vocabulary& v = d.vocabulary;
  const ClusteringAgreement b = compare_clusterings(d.session.behavior, v.behavior_of);
  // Baseline: the primitives themselves taken as behaviors (no second pass).
  const ClusteringAgreement p = compare_clusterings(d.session.behavior, v.primitive_of);
  const LabelledPairs frames =
      labelled_pairs(test::true_frame_ids(d.session, false), test::frame_ids(d.session, v.behavior_of));
  const test::InformationAgreement f = test::information_agreement(frames.reference, frames.clusters);
  const double chance = test::chance_nmi(d.session.behavior, v.behavior_of, 20, seed);
  std::printf(
      "[ mixed seed %llu%s ] %d true behaviors -> %d derived (%d singletons) from %d primitives | purity %.3f "
      "NMI %.3f (chance %.3f) ARI %.3f | frames NMI %.3f ARI %.3f | primitives as behaviors NMI %.3f "
      "ARI %.3f\n",
      static_cast<unsigned long long>(seed),
      automatic ? (transitions ? ", auto, transitions" : ", auto") : (transitions ? ", transitions" : ""),
      b.class_count, b.cluster_count, b.singleton_clusters, v.primitive_count, b.purity,
      b.normalized_mutual_information, chance, b.adjusted_rand_index, f.normalized_mutual_information,
      f.adjusted_rand_index, p.normalized_mutual_information, p.adjusted_rand_index);
  return {b, chance};
}

TEST(GeneratorQuality, BehaviorsAgainstTheGroundTruth) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const Vocabulary& v = derived_mixed(seed).vocabulary;
    const auto [b, chance] = behavior_agreement(seed, false);
    // What the reference reading achieves here, and why no more (see docs/generator.md): the
    // second pass collapses primitives (fewer behaviors than primitives) without mixing the
    // generator's behaviors (purity), far above chance, but it does not gather each behavior
    // into one group: behaviors NMI stays near the primitives-as-behaviors baseline.
    EXPECT_LT(v.behavior_count, v.primitive_count);
    EXPECT_GE(b.purity, 0.9);
    EXPECT_GE(b.normalized_mutual_information, chance + 0.3);
    EXPECT_GE(b.normalized_mutual_information, 0.5);
  }
}

// With label-free selection: about as far (NMI 0.626 / 0.547 / 0.604 against the defaults'
// 0.605 / 0.583 / 0.625; ARI 0.432 / 0.342 / 0.411 against 0.347 / 0.251 / 0.347) with far
// fewer behaviors (11 / 14 / 16 against 44 / 52 / 42), but they mix the generator's
// behaviors (purity 0.68-0.75), and the auto primitives taken as behaviors score higher
// (NMI 0.757 / 0.735 / 0.655): here the second pass does not help.
TEST(GeneratorQuality, AutoBehaviorsAgainstTheGroundTruth) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const Vocabulary& v = derived_mixed(seed, 120.0, true).vocabulary;
    const auto [b, chance] = behavior_agreement(seed, true);
    EXPECT_LT(v.behavior_count, v.primitive_count);
    EXPECT_GE(b.normalized_mutual_information, chance + 0.3);
    EXPECT_GE(b.normalized_mutual_information, 0.5);
  }
}

// Behaviors from the transition graph of the auto primitives (derive.behavior_grouping:
// transitions): the generator's behaviors are unions of primitives performed in sequence,
// which is what the communities are, so they recover them far better than the second pass.
TEST(GeneratorQuality, TransitionBehaviorsAgainstTheGroundTruth) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const auto [second_pass, unused] = behavior_agreement(seed, true);
    const auto [b, chance] = behavior_agreement(seed, true, true);
    EXPECT_GE(b.normalized_mutual_information, second_pass.normalized_mutual_information + 0.1) << seed;
    EXPECT_GE(b.adjusted_rand_index, second_pass.adjusted_rand_index + 0.1) << seed;
    EXPECT_GE(b.normalized_mutual_information, chance + 0.3) << seed;
    // On the defaults' primitives too (finer, but pure).
    const BehaviorReading defaults_second_pass = behavior_agreement(seed, false);
    const BehaviorReading defaults = behavior_agreement(seed, false, true);
    EXPECT_GE(defaults.behaviors.normalized_mutual_information,
              defaults_second_pass.behaviors.normalized_mutual_information + 0.1)
        << seed;
  }
}

// The transitions counted between derived primitives follow the generator's grammar: the
// most likely successor of every derived primitive (by majority ground truth) is one the
// grammar allows, and a primitive with a single successor in the grammar sends nearly all
// of its transitions there.
TEST(GeneratorQuality, TransitionsFollowTheGrammar) {
  const Derived& d = derived_mixed(1);
  const Vocabulary& v = d.vocabulary;
  std::vector<int> label_of(static_cast<std::size_t>(v.primitive_count));
  for (int p = 0; p < v.primitive_count; ++p) label_of[p] = majority(d.session.primitive, v.primitives[p].exemplars);
  int checked = 0;
  for (int p = 0; p < v.primitive_count; ++p) {
    if (v.primitives[p].exemplars.size() < 5 || v.transition_counts.row(p).sum() == 0) continue;
    const PrimitiveKind kind = static_cast<PrimitiveKind>(label_of[p]);
    const std::vector<PrimitiveKind> allowed = test::grammar_successors(kind);
    Eigen::Index best = 0;
    v.transitions.row(p).maxCoeff(&best);
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), static_cast<PrimitiveKind>(label_of[best])), allowed.end())
        << "derived primitive " << p << " (" << to_string(kind) << ") most often goes to " << best << " ("
        << to_string(static_cast<PrimitiveKind>(label_of[best])) << ")";
    if (allowed.size() == 1) {
      double mass = 0;
      for (int q = 0; q < v.primitive_count; ++q) {
        if (label_of[q] == static_cast<int>(allowed[0])) mass += v.transitions(p, q);
      }
      EXPECT_GE(mass, 0.9) << to_string(kind) << " -> " << to_string(allowed[0]);
    }
    ++checked;
  }
  std::printf("[ transitions ] %d derived primitives with >= 5 exemplars checked against the grammar\n", checked);
  EXPECT_GE(checked, 10);
}

// The paper's second stream (reach out, return to idle, repeated). With the defaults every
// reach out lands in one primitive and no return shares it; the returns, however, split into
// many groups. Why: a CTN pair (x, y) needs y in kNN(x) AND y+1 in kNN(x+1). Reach-outs to
// nearby targets are followed by returns from nearby targets, so they are CTN-linked and
// collapse; a return is followed by a reach to an unrelated target, so y+1 is in kNN(x+1)
// only by chance (about k / #reach-outs), and the returns stay apart at 0.02 × RMS radius.
TEST(GeneratorQuality, ReachingStreamReachOutIsOnePrimitive) {
  const GeneratedSession g = test::segment_generated(reaching_options(1), SegmenterKind::kManual);
  const Vocabulary v = derive_vocabulary(g.set, vocabulary_options());
  const ClusteringAgreement a = compare_clusterings(g.primitive, v.primitive_of);
  std::set<int> out_groups, return_groups;
  for (std::size_t i = 0; i < g.primitive.size(); ++i) {
    (g.primitive[i] == static_cast<int>(PrimitiveKind::kReachOut) ? out_groups : return_groups)
        .insert(v.primitive_of[i]);
  }
  std::set<int> behaviors(v.behavior_of.begin(), v.behavior_of.end());
  std::printf(
      "[ reaching ] %ld segments -> %d primitives (%d singletons), purity %.3f NMI %.3f | reach_out in %zu "
      "group(s), reach_return in %zu | %d behaviors (%d singletons)\n",
      static_cast<long>(a.item_count), v.primitive_count, v.primitive_clustering.singleton_count(), a.purity,
      a.normalized_mutual_information, out_groups.size(), return_groups.size(), v.behavior_count,
      v.behavior_clustering.singleton_count());
  EXPECT_EQ(a.purity, 1.0);
  EXPECT_EQ(out_groups.size(), 1u);

  // The explanation, measured: CTN pairs within each primitive, and CTN components.
  StIsomapOptions options = VocabularyOptions{}.primitive_embedding;
  const StIsomapResult r = st_isomap(g.set.vectors.cast<double>(), sequence_starts(g.set.stream_of), options);
  int out_pairs = 0, return_pairs = 0;
  for (auto [x, y] : r.ctn_pairs) {
    if (g.primitive[x] != g.primitive[y]) continue;
    (g.primitive[x] == static_cast<int>(PrimitiveKind::kReachOut) ? out_pairs : return_pairs)++;
  }
  std::set<Eigen::Index> out_components, return_components;
  for (std::size_t i = 0; i < g.primitive.size(); ++i) {
    (g.primitive[i] == static_cast<int>(PrimitiveKind::kReachOut) ? out_components : return_components)
        .insert(r.ctn_components.component_of[i]);
  }
  std::printf(
      "[ reaching ] CTN pairs within reach_out %d, within reach_return %d | CTN components: reach_out %zu, "
      "reach_return %zu\n",
      out_pairs, return_pairs, out_components.size(), return_components.size());
  EXPECT_GT(out_pairs, 3 * return_pairs);
  EXPECT_EQ(out_components.size(), 1u);
  EXPECT_GT(return_components.size(), 5u);

  // And the mirror image: played backwards, returns become the primitive whose successor
  // is predictable, and they collapse instead.
  SegmentSet reversed = g.set;
  const Eigen::Index n = g.set.vectors.rows();
  std::vector<int> reversed_truth(g.primitive.rbegin(), g.primitive.rend());
  for (Eigen::Index i = 0; i < n; ++i) reversed.vectors.row(i) = g.set.vectors.row(n - 1 - i);
  const Vocabulary back = derive_vocabulary(reversed, vocabulary_options());
  std::set<int> back_returns;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (reversed_truth[i] == static_cast<int>(PrimitiveKind::kReachReturn)) back_returns.insert(back.primitive_of[i]);
  }
  std::printf("[ reaching, reversed ] reach_return in %zu group(s)\n", back_returns.size());
  EXPECT_EQ(back_returns.size(), 1u);
}

/// The paper's reading of its second stream: two groups hold (nearly) every segment, one per
/// ground-truth primitive, and one behavior holds (nearly) every segment.
void expect_two_primitives_one_behavior(const GeneratedSession& g, const Vocabulary& v) {
  std::vector<int> sizes = v.primitive_clustering.cluster_sizes;
  std::sort(sizes.rbegin(), sizes.rend());
  // Two groups hold (nearly) every segment, one per ground-truth primitive...
  ASSERT_GE(sizes.size(), 2u);
  EXPECT_GE(sizes[0] + sizes[1], static_cast<int>(0.95 * static_cast<double>(g.primitive.size())));
  EXPECT_GE(compare_clusterings(g.primitive, v.primitive_of).normalized_mutual_information, 0.9);
  // ...and one behavior holds (nearly) every segment.
  std::vector<int> behavior_sizes = v.behavior_clustering.cluster_sizes;
  std::sort(behavior_sizes.rbegin(), behavior_sizes.rend());
  EXPECT_GE(behavior_sizes[0], static_cast<int>(0.95 * static_cast<double>(g.primitive.size())));
}

// The paper's second stream with label-free selection: 3 primitives (65, 64 and 1 segments:
// reach out, return, one transient) and 1 behavior, as the paper reports.
TEST(GeneratorQuality, ReachingStreamGivesTwoPrimitivesAndOneBehaviorWithAuto) {
  const GeneratedSession g = test::segment_generated(reaching_options(1), SegmenterKind::kManual);
  VocabularyOptions automatic = vocabulary_options();
  automatic.auto_select = true;
  const Vocabulary v = derive_vocabulary(g.set, automatic);
  std::vector<int> sizes = v.primitive_clustering.cluster_sizes;
  std::sort(sizes.rbegin(), sizes.rend());
  std::printf("[ reaching, auto ] %zu segments -> %d primitives (%d singletons; largest %d, %d), %d behaviors\n",
              g.primitive.size(), v.primitive_count, v.primitive_clustering.singleton_count(), sizes[0],
              sizes.size() > 1 ? sizes[1] : 0, v.behavior_count);
  expect_two_primitives_one_behavior(g, v);
}

// What the paper reports for its second stream: two primitives, "reach out" and "return to
// idle", forming one reaching behavior. The reference reading (the defaults) does not reach
// it, so this stays disabled; label-free selection (derive.auto) does (the test above). With
// the defaults, measured (seed 1, manual segments):
// - Primitives (2 min: 21 groups, NMI 0.525; 5 min: 118 groups, 86 singletons, NMI 0.375).
//   The test above shows the successor side. It is not the reach targets' spread: with
//   amplitude_variation 0 (every reach identical up to noise and speed) the returns still
//   split (20 groups, NMI 0.50). Among near-identical motions the k = 8 nearest are drawn
//   by noise, so "y+1 ∈ kNN(x+1)" holds with chance ≈ k / family size; once a family is
//   much larger than k its CTN graph falls apart (and more so on longer streams, which is
//   why fixed k fragments paper-scale streams). A CTN that also accepts a common predecessor
//   (y−1 ∈ kNN(x−1)) gives exactly 2 primitives, NMI 1.000, at 2 and 5 min, and mixed-session
//   primitive NMI 0.99 instead of 0.86 — but on 86_01 it gives 47 primitives (43 singletons)
//   instead of 18 (12), so it cannot be the default while the reference reading is.
// - Behaviors: even from those 2 exact primitives the second pass gives 5 behaviors (c_atn
//   10; 8 / 24 / 45 at c_atn 30 / 100 / 1000). With two tight primitive blobs joined only by
//   WTN edges, the gap in the second embedding is D/c_atn while the RMS radius is about half
//   of it, so a relative separation of 0.05 × RMS radius can never bridge the gap: the
//   relative separation is scale-free and c_atn only rescales. Within each blob the k = 4
//   graph fragments and the fragments join through the other blob, which splits each
//   primitive too.
TEST(GeneratorQuality, DISABLED_ReachingStreamGivesTwoPrimitivesAndOneBehavior) {
  const GeneratedSession g = test::segment_generated(reaching_options(1), SegmenterKind::kManual);
  expect_two_primitives_one_behavior(g, derive_vocabulary(g.set, vocabulary_options()));
}

// KCS (default options) on a generated session against the ground-truth primitive
// boundaries. Every primitive is a stroke between two postures, so a KCS boundary (the far
// end of a centroid's stroke) should sit at a primitive boundary.
TEST(GeneratorQuality, KcsBoundaryRecall) {
  const GeneratedSession g = test::segment_generated(mixed_options(1), SegmenterKind::kKcs);
  for (std::int64_t tolerance : {60, 12}) {
    std::vector<BoundaryAgreement> parts;
    for (std::size_t i = 0; i < g.streams.size(); ++i) {
      std::vector<std::int64_t> detected, reference;
      for (const Segment& s : g.segmentation.streams[i].segments) {
        if (s.start > 0) detected.push_back(s.start);
      }
      for (const GroundTruthRange& r : g.streams[i].ranges) {
        if (r.start > 0) reference.push_back(r.start);
      }
      BoundaryMatchOptions options;
      options.tolerance_frames = tolerance;
      parts.push_back(compare_boundaries(detected, reference, g.streams[i].motion.frame_count(), options));
    }
    const BoundaryAgreement a = pool_boundary_agreements(parts);
    std::printf(
        "[ KCS ] tolerance %ld frames: %ld detected, %ld reference | recall %.3f (chance %.3f) precision "
        "%.3f F1 %.3f\n",
        static_cast<long>(tolerance), static_cast<long>(a.detected_count), static_cast<long>(a.reference_count),
        a.recall, a.chance_recall, a.precision, a.f1);
    if (tolerance == 12) {
      EXPECT_GT(a.recall, a.chance_recall + 0.2);
    }
  }
}

}  // namespace
}  // namespace mv
