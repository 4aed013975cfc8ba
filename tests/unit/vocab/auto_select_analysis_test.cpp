// Analysis, not a check (disabled; run with --gtest_also_run_disabled_tests): the derivation of
// CMU 86_01 at 120 Hz and decimated to 30 Hz over a grid of both passes' k and dimensions and
// the behavior separation, with label-free scores of each result beside its behavior scores
// against the action labels. Writes one CSV row per setting to $MV_ANALYSIS_CSV (and the
// primitive pass's rows to $MV_ANALYSIS_CSV.primitives). The stability column uses 4 noisy
// copies at $MV_ANALYSIS_ALPHA (default 0.2) × the median nearest-neighbour distance; it is
// how the behavior rule of auto_select.hpp was found (docs/results.md, "Label-free selection").

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

#include "cmu_86_01.hpp"
#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/eval/clustering_metrics.hpp"
#include "engine/eval/frame_labels.hpp"
#include "engine/eval/sequence_modularity.hpp"
#include "engine/segment/segmentation.hpp"
#include "engine/vocab/auto_select.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/config/profiles.hpp"

namespace mv {
namespace {

std::vector<int> as_int(const std::vector<Eigen::Index>& v) { return std::vector<int>(v.begin(), v.end()); }

void run_take(const std::string& name, int step, std::ofstream& csv, std::ofstream& primitives_csv) {
  const Motion m = test::take_86_01(step);
  const Eigen::Index frames = m.frames.rows();
  const SessionSegmentation s =
      segment_session(std::vector<Motion>{m}, resolve_profile(m.skeleton, io::builtin_profiles()), SegmentOptions{});
  const StreamSegmentation& stream = s.streams[0];
  const std::vector<int> actions = frame_labels(test::actions_86_01(step), static_cast<int>(frames));
  const PointMatrix points = stream.normalized.cast<double>();
  const std::vector<Eigen::Index> starts = {0};
  const std::vector<int> stream_of(stream.segments.size(), 0);
  std::vector<FrameRange> segment_ranges;
  for (const Segment& seg : stream.segments) segment_ranges.push_back({seg.start, seg.end});
  const std::vector<int> action_of_segment = majority_labels(segment_ranges, test::actions_86_01(step));
  const VocabularyOptions base;
  {
    SegmentSet set;
    set.vectors = stream.normalized;
    set.stream_of.assign(stream.segments.size(), 0);
    for (const Segment& seg : stream.segments) set.durations_s.push_back(seg.length() * m.frame_time_s);
    VocabularyOptions automatic = base;
    automatic.auto_select = true;
    automatic.sampling.samples = 3;
    const Vocabulary v = derive_vocabulary(set, automatic);
    const auto& e = *v.selection;
    std::vector<LabelledRange> ranges;
    for (size_t j = 0; j < stream.segments.size(); ++j) {
      ranges.push_back({stream.segments[j].start, stream.segments[j].end, v.behavior_of[j]});
    }
    const LabelledPairs pairs = labelled_pairs(actions, frame_labels(ranges, static_cast<int>(frames)));
    const ContingencyTable behaviors = contingency_table(pairs.reference, pairs.clusters);
    std::printf(
        "[ auto %s ] %d primitives (%d singletons), %d behaviors (%d singletons): behaviors vs actions NMI %.3f ARI "
        "%.3f\n",
        name.c_str(), v.primitive_count, v.primitive_clustering.singleton_count(), v.behavior_count,
        v.behavior_clustering.singleton_count(), normalized_mutual_information(behaviors),
        adjusted_rand_index(behaviors));
    std::printf("[ auto %s ] primitives k %d dims %d sep %.4f | behaviors k %d dims %d sep %.4f\n", name.c_str(),
                e.primitives.chosen_k, e.primitives.chosen_dims, e.primitives.chosen_separation, e.behaviors.chosen_k,
                e.behaviors.chosen_dims, e.behaviors.chosen_separation);
    std::printf("  behavior modularity x stability by dims:");
    for (const double x : e.behaviors.dims_score) std::printf(" %.4f", x);
    std::printf("\n  separations/clusters/modularity/stability:");
    for (size_t i = 0; i < e.behaviors.separations.size(); ++i) {
      std::printf(" %.3f/%d/%.3f/%.3f", e.behaviors.separations[i], e.behaviors.clusters[i], e.behaviors.modularity[i],
                  e.behaviors.stability[i]);
    }
    std::printf("\n");
    for (const auto* pass : {&e.primitives, &e.behaviors}) {
      std::printf("  rv:");
      for (Eigen::Index i = 0; i < pass->residual_variance.size(); ++i)
        std::printf(" %.5f", pass->residual_variance[i]);
      std::printf(" | k:");
      for (size_t i = 0; i < pass->k.size(); ++i)
        std::printf(" %d(%d,%.3f)", pass->k[i], pass->components[i], pass->geodesic_correlation[i]);
      std::printf("\n");
    }
  }
  // Perturbed copies: Gaussian noise of `alpha` × the median nearest-neighbour distance per
  // segment vector (about what sampling at another frame rate moves a vector).
  const double alpha = std::getenv("MV_ANALYSIS_ALPHA") ? std::atof(std::getenv("MV_ANALYSIS_ALPHA")) : 0.2;
  const int copies = 4;
  std::vector<double> nearest;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < points.rows(); ++j) {
      if (j != i) best = std::min(best, (points.row(i) - points.row(j)).norm());
    }
    nearest.push_back(best);
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  const double sigma = alpha * nearest[nearest.size() / 2] / std::sqrt(static_cast<double>(points.cols()));
  std::vector<PointMatrix> noisy;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, sigma);
  for (int r = 0; r < copies; ++r) {
    PointMatrix q = points;
    for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] += gauss(rng);
    noisy.push_back(q);
  }
  for (const int pk : {5, 6, 7, 8, 9, 10, 12}) {
    for (const int pd : {2, 3, 4, 5}) {
      StIsomapOptions p = base.primitive_embedding;
      p.k = pk;
      p.dims = pd;
      const StIsomapResult first = st_isomap(points, starts, p);
      std::vector<StIsomapResult> first_noisy;
      for (const PointMatrix& q : noisy) first_noisy.push_back(st_isomap(q, starts, p));
      for (int i = 0; i < 24; ++i) {
        SweepAndPruneOptions c;
        c.relative_separation = 0.002 * std::pow(0.2 / 0.002, i / 23.0);
        const Clustering clusters = cluster_sweep_and_prune(first.embedding, c);
        const ClusteringAgreement a = compare_clusterings(action_of_segment, clusters.label);
        const ClusteringAgreement ctn = compare_clusterings(as_int(first.ctn_components.component_of), clusters.label);
        primitives_csv << name << ',' << pk << ',' << pd << ',' << c.relative_separation << ','
                       << clusters.cluster_count << ',' << clusters.singleton_count() << ',' << a.purity << ','
                       << a.chance_purity << ',' << ctn.adjusted_rand_index << ',' << ctn.normalized_mutual_information
                       << ',' << sequence_modularity(clusters.label, stream_of) << '\n';
      }
      for (const int bk : {3, 4, 5, 6, 8}) {
        for (const int bd : {2, 3}) {
          for (const double batn : {3.0, 10.0, 30.0}) {
            StIsomapOptions b = base.behavior_embedding;
            b.k = bk;
            b.dims = bd;
            b.c_atn = batn;
            const StIsomapResult second = st_isomap(first.embedding, starts, b);
            std::vector<StIsomapResult> second_noisy;
            for (const StIsomapResult& f : first_noisy) second_noisy.push_back(st_isomap(f.embedding, starts, b));
            for (int i = 0; i < 24; ++i) {
              SweepAndPruneOptions c;
              c.relative_separation = 0.005 * std::pow(0.4 / 0.005, i / 23.0);
              const Clustering clusters = cluster_sweep_and_prune(second.embedding, c);
              double stability = 0;
              for (const StIsomapResult& q : second_noisy) {
                stability += adjusted_rand_index(
                                 contingency_table(clusters.label, cluster_sweep_and_prune(q.embedding, c).label)) /
                             copies;
              }
              std::vector<LabelledRange> ranges;
              for (size_t j = 0; j < stream.segments.size(); ++j) {
                ranges.push_back({stream.segments[j].start, stream.segments[j].end, clusters.label[j]});
              }
              const LabelledPairs pairs = labelled_pairs(actions, frame_labels(ranges, static_cast<int>(frames)));
              const ContingencyTable table = contingency_table(pairs.reference, pairs.clusters);
              const ContingencyTable ctn =
                  contingency_table(as_int(second.ctn_components.component_of), clusters.label);
              csv << name << ',' << pk << ',' << pd << ',' << bk << ',' << bd << ',' << batn << ','
                  << c.relative_separation << ',' << clusters.cluster_count << ',' << clusters.singleton_count() << ','
                  << normalized_mutual_information(table) << ',' << adjusted_rand_index(table) << ','
                  << sequence_modularity(clusters.label, stream_of) << ',' << adjusted_rand_index(ctn) << ','
                  << second.ctn_pairs.size() << ',' << first.ctn_pairs.size() << ','
                  << (first.residual_variance.size() >= pd ? first.residual_variance[pd - 1] : -1.0) << ','
                  << (second.residual_variance.size() >= bd ? second.residual_variance[bd - 1] : -1.0) << ','
                  << stability << '\n';
            }
          }
        }
      }
    }
  }
}

TEST(AutoSelectAnalysis, DISABLED_Grid86_01) {
  const char* path = std::getenv("MV_ANALYSIS_CSV");
  ASSERT_NE(path, nullptr) << "set MV_ANALYSIS_CSV";
  std::ofstream csv(path);
  csv << "take,pk,pd,bk,bd,batn,bsep,clusters,singletons,nmi,ari,modularity,ctn_ari,ctn2,ctn1,rv1,rv2,stab\n";
  std::ofstream primitives_csv(std::string(path) + ".primitives");
  primitives_csv << "take,pk,pd,psep,clusters,singletons,purity,chance,ctn_ari,ctn_nmi,modularity\n";
  run_take("120", 1, csv, primitives_csv);
  run_take("30", 4, csv, primitives_csv);
}

}  // namespace
}  // namespace mv
