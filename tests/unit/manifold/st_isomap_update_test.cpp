// st_isomap_keeping and st_isomap_update (engine/manifold/st_isomap_update.hpp) against
// st_isomap from scratch on designed trajectories (perf/swiss_roll_paths.hpp): keeping the
// geodesics changes nothing; appending sequences and updating agrees with a full run; a
// prior that does not fit is refused.

#include "engine/manifold/st_isomap_update.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "engine/manifold/geodesics.hpp"
#include "perf/swiss_roll_paths.hpp"

namespace mv {
namespace {

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

perf::Roll first_sequences(const perf::Roll& all, int sequences, int samples) {
  perf::Roll part;
  part.points = all.points.topRows(static_cast<Eigen::Index>(sequences) * samples);
  for (const Eigen::Index s : all.starts) {
    if (s < part.points.rows()) part.starts.push_back(s);
  }
  return part;
}

TEST(StIsomapKeeping, EqualsStIsomapAndLeavesItsGeodesics) {
  const perf::Roll roll = perf::swiss_roll_paths(8, 60, 3);
  StIsomapOptions o = perf::roll_options();
  o.residual_variance = true;
  const StIsomapResult exact = st_isomap(roll.points, roll.starts, o);
  ASSERT_EQ(exact.summary.status, StIsomapStatus::ok) << exact.summary.message;
  MemoryGeodesicStore store(roll.points.rows());
  const StIsomapResult kept = st_isomap_keeping(roll.points, roll.starts, o, store);
  ASSERT_EQ(kept.summary.status, StIsomapStatus::ok) << kept.summary.message;
  EXPECT_LT(relative_difference(kept.embedding, exact.embedding), 1e-9);
  EXPECT_LT((kept.residual_variance - exact.residual_variance).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(kept.summary.prior_points, 0);
  EXPECT_EQ(kept.summary.graph_edges, exact.summary.graph_edges);
  // The store holds the geodesics of st_isomap's graph, as the in-memory path computes them.
  StIsomapResult parts;
  const GeodesicResult paths = geodesic_distances(st_isomap_graph(roll.points, roll.starts, o, parts));
  EXPECT_EQ((store.matrix().array() != paths.distances.array()).count(), 0);
}

TEST(StIsomapUpdate, AppendedSequencesAgreeWithAFullRun) {
  const int samples = 60;
  const perf::Roll all = perf::swiss_roll_paths(12, samples, 4);
  const perf::Roll old = first_sequences(all, 11, samples);
  StIsomapOptions o = perf::roll_options();
  o.residual_variance = true;
  MemoryGeodesicStore old_store(old.points.rows());
  NeighborhoodGraph old_graph;
  const StIsomapResult before = st_isomap_keeping(old.points, old.starts, o, old_store, &old_graph);
  ASSERT_EQ(before.summary.status, StIsomapStatus::ok) << before.summary.message;
  EXPECT_EQ(old_graph.edge_count(), before.summary.graph_edges);

  // With the kept graph as the prior's, the same result as with a rebuilt one.
  MemoryGeodesicStore with_graph_store(all.points.rows());
  const StIsomapResult with_graph =
      st_isomap_update(all.points, all.starts, o, {&old_store, before.embedding, &old_graph}, with_graph_store);

  MemoryGeodesicStore updated_store(all.points.rows()), full_store(all.points.rows());
  const StIsomapResult updated =
      st_isomap_update(all.points, all.starts, o, {&old_store, before.embedding}, updated_store);
  const StIsomapResult full = st_isomap_keeping(all.points, all.starts, o, full_store);
  ASSERT_EQ(updated.summary.status, StIsomapStatus::ok) << updated.summary.message;
  ASSERT_EQ(full.summary.status, StIsomapStatus::ok);
  EXPECT_EQ(updated.summary.prior_points, old.points.rows());
  EXPECT_EQ((with_graph_store.matrix().array() != updated_store.matrix().array()).count(), 0);
  EXPECT_EQ(with_graph.embedding, updated.embedding);
  EXPECT_EQ(updated.summary.graph_edges, full.summary.graph_edges);
  // Distances to within the incremental update's tightness slack (incremental.cpp, 1e-6
  // relative, plus float rounding); the embedding, what the user sees, within 1e-6.
  const Eigen::ArrayXXf scale = full_store.matrix().array().max(1e-30f);
  EXPECT_LT(((updated_store.matrix() - full_store.matrix()).array().abs() / scale).maxCoeff(), 1.2e-6);
  EXPECT_LT(relative_difference(updated.embedding, full.embedding), 1e-6);
  EXPECT_LT(relative_difference(updated.eigenvalues, full.eigenvalues), 1e-8);
  EXPECT_LT((updated.residual_variance - full.residual_variance).cwiseAbs().maxCoeff(), 1e-6);

  // Updates chain: one more sequence appended to the updated state.
  const perf::Roll next = perf::swiss_roll_paths(13, samples, 6);
  perf::Roll extended = all;
  extended.points.conservativeResize(all.points.rows() + samples, 3);
  extended.points.bottomRows(samples) = next.points.bottomRows(samples);
  extended.starts.push_back(all.points.rows());
  MemoryGeodesicStore again_store(extended.points.rows()), again_full_store(extended.points.rows());
  const StIsomapResult again =
      st_isomap_update(extended.points, extended.starts, o, {&updated_store, updated.embedding}, again_store);
  const StIsomapResult again_full = st_isomap_keeping(extended.points, extended.starts, o, again_full_store);
  ASSERT_EQ(again.summary.status, StIsomapStatus::ok) << again.summary.message;
  EXPECT_EQ(again.summary.prior_points, all.points.rows());
  EXPECT_LT(relative_difference(again.embedding, again_full.embedding), 1e-6);
}

TEST(StIsomapUpdate, APriorThatDoesNotFitIsRefused) {
  const int samples = 40;
  const perf::Roll all = perf::swiss_roll_paths(4, samples, 5);
  const perf::Roll old = first_sequences(all, 3, samples);
  const StIsomapOptions o = perf::roll_options();
  MemoryGeodesicStore old_store(old.points.rows());
  const StIsomapResult before = st_isomap_keeping(old.points, old.starts, o, old_store);
  ASSERT_EQ(before.summary.status, StIsomapStatus::ok);
  MemoryGeodesicStore out(all.points.rows());
  // A sequence that runs across the prior's end (the last two joined into one).
  std::vector<Eigen::Index> joined(all.starts.begin(), all.starts.end() - 1);
  EXPECT_THROW(st_isomap_update(all.points, joined, o, {&old_store, before.embedding}, out), std::invalid_argument);
  // An embedding of other dimensions, a store of the wrong size, no geodesics.
  EXPECT_THROW(st_isomap_update(all.points, all.starts, o, {&old_store, Eigen::MatrixXd(old.points.rows(), 3)}, out),
               std::invalid_argument);
  MemoryGeodesicStore small(all.points.rows() - 1);
  EXPECT_THROW(st_isomap_update(all.points, all.starts, o, {&old_store, before.embedding}, small),
               std::invalid_argument);
  EXPECT_THROW(st_isomap_update(all.points, all.starts, o, {nullptr, before.embedding}, out), std::invalid_argument);
}

}  // namespace
}  // namespace mv
