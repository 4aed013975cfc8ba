#pragma once
// Shared by the generator's quality tests: a generated session segmented (manually at the
// ground-truth primitive ranges, or by KCS) and laid out as derive_vocabulary's input,
// with the ground truth of every segment.

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/eval/clustering_metrics.hpp"
#include "engine/eval/frame_labels.hpp"
#include "engine/generator/generator.hpp"
#include "engine/segment/segmentation.hpp"
#include "engine/numeric/random.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/config/profiles.hpp"

namespace mv::test {

struct GeneratedSession {
  std::vector<GeneratedStream> streams;
  SessionSegmentation segmentation;
  SegmentSet set;
  /// Ground truth of each segment (session order): primitive and behavior as ints.
  std::vector<int> primitive;
  std::vector<int> behavior;
};

/// Segments session `session` of `options`: kManual = the ground-truth primitive ranges.
inline GeneratedSession segment_generated(const GeneratorOptions& options, SegmenterKind method, int session = 0) {
  GeneratedSession g;
  g.streams = generate_session(options, session);
  std::vector<Motion> motions;
  std::vector<std::vector<Segment>> manual;
  for (const GeneratedStream& s : g.streams) {
    motions.push_back(s.motion);
    manual.emplace_back();
    for (const GroundTruthRange& r : s.ranges) manual.back().push_back({r.start, r.end, 0});
  }
  SegmentOptions segment_options;
  segment_options.method = method;
  g.segmentation = segment_session(motions, resolve_profile(motions[0].skeleton, io::builtin_profiles()),
                                   segment_options, method == SegmenterKind::kManual ? manual : decltype(manual){});
  Eigen::Index rows = 0;
  for (const StreamSegmentation& s : g.segmentation.streams) rows += s.normalized.rows();
  g.set.vectors.resize(rows, g.segmentation.streams[0].normalized.cols());
  g.set.normalized_frames = segment_options.normalized_frames;
  rows = 0;
  for (std::size_t i = 0; i < g.segmentation.streams.size(); ++i) {
    const StreamSegmentation& s = g.segmentation.streams[i];
    g.set.vectors.middleRows(rows, s.normalized.rows()) = s.normalized;
    rows += s.normalized.rows();
    std::vector<LabelledRange> primitive_ranges, behavior_ranges;
    std::vector<FrameRange> segments;
    for (const GroundTruthRange& r : g.streams[i].ranges) {
      primitive_ranges.push_back({r.start, r.end, static_cast<int>(r.primitive)});
      behavior_ranges.push_back({r.start, r.end, static_cast<int>(r.behavior)});
    }
    for (const Segment& seg : s.segments) {
      g.set.stream_of.push_back(static_cast<int>(i));
      g.set.durations_s.push_back(seg.length() * motions[i].frame_time_s);
      segments.push_back({seg.start, seg.end});
    }
    // Each segment takes the ground truth covering most of its frames (exact for kManual).
    for (int label : majority_labels(segments, primitive_ranges)) g.primitive.push_back(label);
    for (int label : majority_labels(segments, behavior_ranges)) g.behavior.push_back(label);
  }
  return g;
}

/// Per-frame ids of every stream, concatenated: each frame takes its segment's id.
inline std::vector<int> frame_ids(const GeneratedSession& g, const std::vector<int>& segment_ids) {
  std::vector<int> out;
  std::size_t next = 0;
  for (std::size_t i = 0; i < g.segmentation.streams.size(); ++i) {
    std::vector<LabelledRange> ranges;
    for (const Segment& s : g.segmentation.streams[i].segments) ranges.push_back({s.start, s.end, segment_ids[next++]});
    const std::vector<int> ids = frame_labels(ranges, g.streams[i].motion.frame_count());
    out.insert(out.end(), ids.begin(), ids.end());
  }
  return out;
}

/// Ground-truth ids of every frame (primitive when `primitive`, else behavior), concatenated.
inline std::vector<int> true_frame_ids(const GeneratedSession& g, bool primitive) {
  std::vector<int> out;
  for (const GeneratedStream& s : g.streams) {
    std::vector<LabelledRange> ranges;
    for (const GroundTruthRange& r : s.ranges) {
      ranges.push_back({r.start, r.end, primitive ? static_cast<int>(r.primitive) : static_cast<int>(r.behavior)});
    }
    const std::vector<int> ids = frame_labels(ranges, s.motion.frame_count());
    out.insert(out.end(), ids.begin(), ids.end());
  }
  return out;
}

/// NMI and ARI without chance purity (whose exact computation costs O(K m² w) per cluster of
/// m items: too slow for frame-level comparisons of tens of thousands of frames).
struct InformationAgreement {
  double normalized_mutual_information = 0;
  double adjusted_rand_index = 0;
};
inline InformationAgreement information_agreement(const std::vector<int>& reference, const std::vector<int>& clusters) {
  const ContingencyTable table = contingency_table(reference, clusters);
  return {normalized_mutual_information(table), adjusted_rand_index(table)};
}

/// Mean NMI of `clusters` against random permutations of `reference` (Fisher-Yates with the
/// portable helpers): what a clustering with these cluster sizes scores by chance.
inline double chance_nmi(const std::vector<int>& reference, const std::vector<int>& clusters, int repeats,
                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> shuffled = reference;
  double sum = 0;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t i = shuffled.size(); i > 1; --i) std::swap(shuffled[i - 1], shuffled[uniform_index(rng, i)]);
    sum += normalized_mutual_information(contingency_table(shuffled, clusters));
  }
  return sum / repeats;
}

/// The generator's grammar written out by hand (generator.hpp): the primitives that may
/// follow `p`. A behavior's last primitive may be followed by any behavior's first.
inline std::vector<PrimitiveKind> grammar_successors(PrimitiveKind p) {
  using P = PrimitiveKind;
  const std::vector<P> starts = {P::kHold, P::kReachOut, P::kGuardUp, P::kWaveRaise, P::kCircleRaise};
  auto with_starts = [&](std::vector<P> v) {
    v.insert(v.end(), starts.begin(), starts.end());
    return v;
  };
  switch (p) {
    case P::kHold:
      return starts;
    case P::kReachOut:
      return {P::kReachReturn};
    case P::kReachReturn:
      return with_starts({});
    case P::kGuardUp:
      return {P::kPunch};
    case P::kPunch:
      return {P::kPunchReturn};
    case P::kPunchReturn:
      return {P::kPunch, P::kGuardDown};
    case P::kGuardDown:
      return starts;
    case P::kWaveRaise:
      return {P::kWaveAcross};
    case P::kWaveAcross:
      return {P::kWaveBack};
    case P::kWaveBack:
      return {P::kWaveAcross, P::kWaveLower};
    case P::kWaveLower:
      return starts;
    case P::kCircleRaise:
      return {P::kCircle};
    case P::kCircle:
      return {P::kCircle, P::kCircleLower};
    case P::kCircleLower:
      return starts;
  }
  return {};
}

}  // namespace mv::test
