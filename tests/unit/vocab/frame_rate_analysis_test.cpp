// Issue #12's diagnosis, not a check: where 86_01 at 120 Hz and decimated to 30 Hz part
// ways. Prints numbers and asserts nothing, so it is disabled; run it with
//   build/tests/test_vocab --gtest_filter='FrameRateAnalysis.*' --gtest_also_run_disabled_tests
// (TIE=0.005 in the environment sets KcsOptions::tie_tolerance).
// It separates three causes by feeding one rate's segments into the other rate's data
// (manual segmentation, so the same DOFs and the same resampling code):
//   boundaries  the 30 Hz boundaries that are not within one 30 Hz frame of a 120 Hz one,
//               with the substructure boundaries before merging at both rates;
//   vectors     the resampled segment vectors of matched segments at the two rates, against
//               the distance from a segment to its nearest other segment (what kNN sees);
//   derivation  the 30 Hz derivation given the 120 Hz boundaries, and the 120 Hz derivation
//               given the 30 Hz boundaries, against the 120 Hz vocabulary.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cmu_86_01.hpp"
#include "engine/eval/clustering_metrics.hpp"
#include "engine/eval/frame_labels.hpp"
#include "engine/segment/kcs.hpp"
#include "engine/segment/segmentation.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/config/profiles.hpp"

namespace mv {
namespace {

constexpr int kStep = 4;

struct Take {
  Motion full, decimated;
  ResolvedProfile profile;
};

const Take& take() {
  static const Take t = [] {
    Take out;
    out.full = test::take_86_01();
    out.decimated = test::take_86_01(kStep);
    out.profile = resolve_profile(out.full.skeleton, io::builtin_profiles());
    return out;
  }();
  return t;
}

StreamSegmentation segment(const Motion& m, const SegmentOptions& options,
                           const std::vector<Segment>* manual = nullptr) {
  SegmentOptions o = options;
  std::vector<std::vector<Segment>> given;
  if (manual) {
    o.method = SegmenterKind::kManual;
    given.push_back(*manual);
  }
  return segment_session(std::vector<Motion>{m}, take().profile, o, given).streams[0];
}

Vocabulary derive(const StreamSegmentation& s, double frame_time_s) {
  SegmentSet set;
  set.vectors = s.normalized;
  set.stream_of.assign(s.segments.size(), 0);
  for (const Segment& seg : s.segments) set.durations_s.push_back(seg.length() * frame_time_s);
  VocabularyOptions o;
  o.sampling.samples = 5;
  return derive_vocabulary(set, o);
}

// Segments of one rate in the other rate's frames (boundaries scaled and rounded).
std::vector<Segment> rescaled(const std::vector<Segment>& segments, double factor, int n_frames) {
  std::vector<Segment> out;
  for (const Segment& s : segments) {
    out.push_back({static_cast<int>(std::lround(s.start * factor)), static_cast<int>(std::lround(s.end * factor)), 0});
  }
  out.back().end = n_frames;
  return out;
}

std::vector<int> labels_at_30hz(const std::vector<Segment>& segments, const std::vector<int>& label, int step,
                                int frames_30) {
  std::vector<LabelledRange> ranges;
  for (std::size_t i = 0; i < segments.size(); ++i) ranges.push_back({segments[i].start, segments[i].end, label[i]});
  const std::vector<int> all = frame_labels(ranges, static_cast<std::int64_t>(frames_30) * step);
  std::vector<int> out;
  for (int f = 0; f < frames_30; ++f) out.push_back(all[static_cast<std::size_t>(f * step)]);
  return out;
}

double ari(const std::vector<int>& a, const std::vector<int>& b) {
  const LabelledPairs p = labelled_pairs(a, b);
  return compare_clusterings(p.reference, p.clusters).adjusted_rand_index;
}

// Relative difference of matched segment vectors: |a - b| / (distance from a to its nearest
// other segment of its own set); median and maximum over segments both sets share (starts
// and ends within one 30 Hz frame).
void report_vectors(const char* what, const StreamSegmentation& a, double scale_a, const StreamSegmentation& b,
                    double scale_b) {
  std::vector<double> ratios, relative;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    for (std::size_t j = 0; j < b.segments.size(); ++j) {
      const double ds = std::abs(a.segments[i].start * scale_a - b.segments[j].start * scale_b);
      const double de = std::abs(a.segments[i].end * scale_a - b.segments[j].end * scale_b);
      if (ds > 1.0 || de > 1.0) continue;
      double nearest = INFINITY;
      for (Eigen::Index k = 0; k < a.normalized.rows(); ++k) {
        if (k != static_cast<Eigen::Index>(i))
          nearest = std::min<double>(nearest, (a.normalized.row(k) - a.normalized.row(i)).norm());
      }
      const double diff = (a.normalized.row(i) - b.normalized.row(j)).norm();
      ratios.push_back(diff / nearest);
      relative.push_back(diff / a.normalized.row(i).norm());
    }
  }
  std::sort(ratios.begin(), ratios.end());
  std::sort(relative.begin(), relative.end());
  const std::size_t n = ratios.size();
  std::printf(
      "[ vectors ] %s: %zu matched | |a-b| / nearest-neighbour distance median %.3f max %.3f | "
      "|a-b| / |a| median %.4f max %.4f\n",
      what, n, n ? ratios[n / 2] : 0.0, n ? ratios.back() : 0.0, n ? relative[n / 2] : 0.0, n ? relative.back() : 0.0);
}

SegmentOptions options() {
  SegmentOptions o;
  if (const char* s = std::getenv("TIE")) o.kcs.tie_tolerance = std::atof(s);
  return o;
}

TEST(FrameRateAnalysis, DISABLED_Boundaries) {
  const Take& t = take();
  const SegmentOptions o = options();
  const StreamSegmentation a = segment(t.full, o), b = segment(t.decimated, o);
  std::printf("[ boundaries ] 120 Hz %zu segments, 30 Hz %zu segments\n", a.segments.size(), b.segments.size());
  for (const Segment& s : b.segments) {
    int best = 1 << 30, at = -1;
    for (const Segment& r : a.segments) {
      if (std::abs(r.start - kStep * s.start) < best) best = std::abs(r.start - kStep * s.start), at = r.start;
    }
    if (best > kStep) {
      std::printf(
          "[ boundaries ] 30 Hz boundary %d (= 120 Hz %d, sources %d): nearest 120 Hz boundary %d (%+.2f 30 Hz "
          "frames)\n",
          s.start, kStep * s.start, s.sources, at, (at - kStep * s.start) / double(kStep));
    }
  }
  for (const Segment& r : a.segments) {
    int best = 1 << 30;
    for (const Segment& s : b.segments) best = std::min(best, std::abs(r.start - kStep * s.start));
    if (best > kStep)
      std::printf("[ boundaries ] 120 Hz boundary %d (sources %d) unmatched at 30 Hz\n", r.start, r.sources);
  }
  // Per substructure, before merging.
  const int first_a = a.first_motion_frame, first_b = b.first_motion_frame;
  const auto ca = substructure_centroids(t.full, t.profile, first_a);
  const auto cb = substructure_centroids(t.decimated, t.profile, first_b);
  const double threshold = o.kcs.threshold * body_height(t.full.skeleton);
  const int wa = static_cast<int>(std::lround(o.kcs.window_s * t.full.fps()));
  const int wb = static_cast<int>(std::lround(o.kcs.window_s * t.decimated.fps()));
  for (std::size_t s = 0; s < ca.size(); ++s) {
    const std::vector<int> ba = kcs_boundaries(ca[s], threshold, wa);
    const std::vector<int> bb = kcs_boundaries(cb[s], threshold, wb);
    int matched = 0;
    for (int x : bb) {
      int best = 1 << 30;
      for (int y : ba) best = std::min(best, std::abs((y + first_a) - kStep * (x + first_b)));
      matched += best <= kStep;
      if (best > kStep)
        std::printf("[ boundaries ]   substructure %zu: 30 Hz %d (120 Hz %d) nearest off by %d 120 Hz frames\n", s,
                    x + first_b, kStep * (x + first_b), best);
    }
    std::printf(
        "[ boundaries ] substructure %zu: %zu at 120 Hz (window %d), %zu at 30 Hz (window %d), %d of the 30 Hz "
        "within one 30 Hz frame\n",
        s, ba.size(), wa, bb.size(), wb, matched);
  }
}

TEST(FrameRateAnalysis, DISABLED_VectorsAndDerivation) {
  const Take& t = take();
  const SegmentOptions o = options();
  const int frames_30 = t.decimated.frame_count();
  const StreamSegmentation a = segment(t.full, o), b = segment(t.decimated, o);
  // 120 Hz boundaries on the 30 Hz data, and 30 Hz boundaries on the 120 Hz data.
  const std::vector<Segment> a_at_30 = rescaled(a.segments, 1.0 / kStep, frames_30);
  const std::vector<Segment> b_at_120 = rescaled(b.segments, kStep, t.full.frame_count());
  const StreamSegmentation c = segment(t.decimated, o, &a_at_30);
  const StreamSegmentation d = segment(t.full, o, &b_at_120);
  report_vectors("120 Hz vs 30 Hz, own boundaries", a, 1.0 / kStep, b, 1.0);
  report_vectors("120 Hz vs 30 Hz, the 120 Hz boundaries rounded to 30 Hz frames", a, 1.0 / kStep, c, 1.0);
  report_vectors("120 Hz vs 30 Hz, the 30 Hz boundaries (same instants)", d, 1.0 / kStep, b, 1.0);

  const Vocabulary va = derive(a, t.full.frame_time_s), vb = derive(b, t.decimated.frame_time_s);
  const Vocabulary vc = derive(c, t.decimated.frame_time_s), vd = derive(d, t.full.frame_time_s);
  const std::vector<int> la = labels_at_30hz(a.segments, va.behavior_of, kStep, frames_30);
  std::printf("[ derivation ] 120 Hz: %d primitives / %d behaviors\n", va.primitive_count, va.behavior_count);
  const auto line = [&](const char* what, const std::vector<Segment>& segs, const Vocabulary& v, int step) {
    std::printf("[ derivation ] %s: %d primitives / %d behaviors, behaviors ARI vs 120 Hz %.3f\n", what,
                v.primitive_count, v.behavior_count, ari(la, labels_at_30hz(segs, v.behavior_of, step, frames_30)));
  };
  line("30 Hz, own boundaries", b.segments, vb, 1);
  line("30 Hz data, 120 Hz boundaries (derivation + sampling share)", c.segments, vc, 1);
  line("120 Hz data, 30 Hz boundaries (segmentation share)", d.segments, vd, kStep);
}

// The 120 Hz reading against the labelled actions (method-notes' table), for the options
// in the environment: what a change of the segmentation costs at the take's own rate.
TEST(FrameRateAnalysis, DISABLED_ReadingAt120Hz) {
  const Take& t = take();
  const StreamSegmentation a = segment(t.full, options());
  const Vocabulary v = derive(a, t.full.frame_time_s);
  const std::vector<LabelledRange> actions = test::actions_86_01();
  std::vector<LabelledRange> clusters;
  for (std::size_t i = 0; i < a.segments.size(); ++i)
    clusters.push_back({a.segments[i].start, a.segments[i].end, v.behavior_of[i]});
  const LabelledPairs p =
      labelled_pairs(frame_labels(actions, t.full.frame_count()), frame_labels(clusters, t.full.frame_count()));
  const ClusteringAgreement agreement = compare_clusterings(p.reference, p.clusters);
  std::printf(
      "[ 120 Hz ] %zu segments | CTN pairs %ld / %ld | %d primitives / %d behaviors | behaviors vs actions "
      "NMI %.3f ARI %.3f\n",
      a.segments.size(), static_cast<long>(v.primitive_summary.ctn_pairs),
      static_cast<long>(v.behavior_summary.ctn_pairs), v.primitive_count, v.behavior_count,
      agreement.normalized_mutual_information, agreement.adjusted_rand_index);
}

}  // namespace
}  // namespace mv
