// Hours-scale methods against the exact one on designed data: block-wise geodesics and the
// streamed MDS equal the in-memory path; landmark Isomap equals classical MDS with m = N and
// agrees with the exact embedding (Procrustes) with few landmarks; the incremental update
// equals a full recompute.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/incremental.hpp"
#include "engine/manifold/landmark_isomap.hpp"
#include "engine/manifold/residual_variance.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "engine/manifold/streamed_mds.hpp"
#include "engine/manifold/warm_mds.hpp"
#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

/// Trajectories across a swiss roll: sequence q runs along the roll (t from 1.5π to 4.5π)
/// at height y_q, with a little seeded jitter so that no two distances tie.
struct Roll {
  PointMatrix points;
  std::vector<Eigen::Index> starts;
};

Roll swiss_roll_paths(int sequences, int samples, unsigned seed, double height = 10.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  Roll roll;
  roll.points.resize(sequences * samples, 3);
  for (int q = 0; q < sequences; ++q) {
    if (q > 0) roll.starts.push_back(q * samples);
    const double y = height * q / std::max(1, sequences - 1) + jitter(rng);
    for (int i = 0; i < samples; ++i) {
      const double t = 1.5 * std::numbers::pi * (1.0 + 2.0 * (i + 0.5 * jitter(rng)) / (samples - 1));
      const Eigen::Index r = q * samples + i;
      roll.points(r, 0) = t * std::cos(t) + jitter(rng);
      roll.points(r, 1) = y;
      roll.points(r, 2) = t * std::sin(t) + jitter(rng);
    }
  }
  return roll;
}

StIsomapOptions roll_options() {
  StIsomapOptions o;
  o.mode = EmbeddingMode::st;
  o.k = 8;
  o.c_atn = -1;
  o.c_ctn = 100;
  o.dims = 2;
  o.join_components = true;
  return o;
}

NeighborhoodGraph roll_graph(const Roll& roll, const StIsomapOptions& o) {
  StIsomapResult step1;
  return st_isomap_graph(roll.points, roll.starts, o, step1);
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

/// RMS distance after the best translation and rotation/reflection of `a` onto `b`, as a
/// fraction of b's extent.
double procrustes_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::MatrixXd ac = a.rowwise() - a.colwise().mean();
  const Eigen::MatrixXd bc = b.rowwise() - b.colwise().mean();
  const Eigen::MatrixXd aligned = test::procrustes_align(ac, bc);
  return std::sqrt((aligned - bc).squaredNorm() / static_cast<double>(b.rows())) / test::extent(bc);
}

TEST(BlockwiseGeodesics, EqualTheInMemoryMatrixFloatForFloat) {
  const Roll roll = swiss_roll_paths(6, 110, 1);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  for (int block : {64, 17, 1000}) {
    GeodesicOptions o;
    o.source_block = block;
    const GeodesicResult exact = geodesic_distances(graph, o);
    ASSERT_EQ(exact.status, GeodesicStatus::ok);
    MemoryGeodesicStore store(graph.vertex_count());
    const BlockwiseGeodesicResult blockwise = blockwise_geodesic_distances(graph, store, o);
    ASSERT_EQ(blockwise.status, GeodesicStatus::ok) << blockwise.message;
    EXPECT_EQ(blockwise.blocks, (graph.vertex_count() + block - 1) / block);
    EXPECT_EQ((store.matrix().array() != exact.distances.array()).count(), 0) << "block " << block;
  }
}

TEST(BlockwiseGeodesics, RowsAreShortestPathsFromAnIndependentDijkstra) {
  const Roll roll = swiss_roll_paths(4, 80, 2);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  MemoryGeodesicStore store(graph.vertex_count());
  ASSERT_EQ(blockwise_geodesic_distances(graph, store).status, GeodesicStatus::ok);
  std::vector<float> row(static_cast<size_t>(graph.vertex_count()));
  double worst = 0;
  for (Eigen::Index s = 0; s < graph.vertex_count(); s += 7) {
    single_source_distances(graph, s, row.data());
    for (Eigen::Index v = 0; v < graph.vertex_count(); ++v) {
      if (v == s) continue;
      worst = std::max(worst, std::abs(double(store.matrix()(s, v)) - row[v]) / row[v]);
    }
  }
  EXPECT_LT(worst, 1e-6);  // float rounding of seeds only (geodesics.hpp)
}

TEST(BlockwiseGeodesics, DisconnectedGraphIsAStatusAndWritesNothing) {
  const Roll roll = swiss_roll_paths(2, 40, 3);
  StIsomapOptions o = roll_options();
  o.mode = EmbeddingMode::spatial;
  o.join_components = false;
  PointMatrix far = roll.points;
  far.bottomRows(40).array() += 1000.0;
  StIsomapResult step1;
  const NeighborhoodGraph graph = st_isomap_graph(far, roll.starts, o, step1);
  MemoryGeodesicStore store(graph.vertex_count());
  const BlockwiseGeodesicResult r = blockwise_geodesic_distances(graph, store);
  EXPECT_EQ(r.status, GeodesicStatus::disconnected_graph);
  EXPECT_EQ(r.blocks, 0);
  EXPECT_NE(r.message.find("2 connected components"), std::string::npos) << r.message;
}

TEST(StreamedMds, EqualsInMemoryClassicalMdsAndResidualVariance) {
  const Roll roll = swiss_roll_paths(6, 100, 4);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  const GeodesicResult exact = geodesic_distances(graph);
  MemoryGeodesicStore store(graph.vertex_count());
  store.write_rows(0, exact.distances);
  MdsOptions o;
  o.dims = 3;
  const MdsResult in_memory = classical_mds(exact.distances, o);
  const MdsResult streamed = streamed_classical_mds(store, o);
  ASSERT_EQ(streamed.summary.status, EigenSolverStatus::converged);
  EXPECT_LT(relative_difference(streamed.embedding, in_memory.embedding), 1e-9);
  EXPECT_LT(relative_difference(streamed.eigenvalues, in_memory.eigenvalues), 1e-12);
  // Reads of a few rows at a time give the same product.
  StreamedDoubleCentredSquaredDistances small(store, 3), large(store, 1000);
  const Eigen::VectorXd x = internal::lanczos_start_vector(store.points());
  Eigen::VectorXd y1(x.size()), y2(x.size());
  small.perform_op(x.data(), y1.data());
  large.perform_op(x.data(), y2.data());
  EXPECT_EQ((y1.array() != y2.array()).count(), 0);
  EXPECT_LT(
      (streamed_residual_variance(store, in_memory.embedding) - residual_variance(exact.distances, in_memory.embedding))
          .cwiseAbs()
          .maxCoeff(),
      1e-12);
}

TEST(StIsomapMethods, BlockwiseEqualsExact) {
  const Roll roll = swiss_roll_paths(6, 100, 5);
  StIsomapOptions o = roll_options();
  const StIsomapResult exact = st_isomap(roll.points, roll.starts, o);
  o.geodesic_method = GeodesicMethod::blockwise;
  Eigen::Index stores_made = 0;
  o.geodesic_store = [&](Eigen::Index n) {
    ++stores_made;
    return std::make_unique<MemoryGeodesicStore>(n);
  };
  const StIsomapResult blockwise = st_isomap(roll.points, roll.starts, o);
  ASSERT_EQ(blockwise.summary.status, StIsomapStatus::ok) << blockwise.summary.message;
  EXPECT_EQ(stores_made, 1);
  EXPECT_EQ(blockwise.summary.geodesic_method, GeodesicMethod::blockwise);
  EXPECT_LT(relative_difference(blockwise.embedding, exact.embedding), 1e-9);
  EXPECT_LT((blockwise.residual_variance - exact.residual_variance).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StIsomapMethods, AutomaticChoosesBySize) {
  StIsomapOptions o;
  o.geodesic_method = GeodesicMethod::automatic;
  o.exact_max_points = 100;
  o.blockwise_max_points = 200;
  EXPECT_EQ(o.method_for(100), GeodesicMethod::exact);
  EXPECT_EQ(o.method_for(101), GeodesicMethod::blockwise);
  EXPECT_EQ(o.method_for(201), GeodesicMethod::landmark);
  o.blockwise_max_points = 50;
  EXPECT_NE(o.Validate(), "");
}

TEST(LandmarkIsomap, MaxMinLandmarksAreTheFarthestPoints) {
  const Roll roll = swiss_roll_paths(3, 60, 6);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  const GeodesicResult exact = geodesic_distances(graph);
  const std::vector<Eigen::Index> chosen = maxmin_landmarks(graph, 20, 7);
  ASSERT_EQ(chosen.size(), 20u);
  for (size_t l = 1; l < chosen.size(); ++l) {
    // Brute force: the point with the largest distance to its nearest earlier landmark.
    double best = -1;
    Eigen::Index arg = -1;
    for (Eigen::Index v = 0; v < graph.vertex_count(); ++v) {
      double nearest = INFINITY;
      for (size_t j = 0; j < l; ++j) nearest = std::min<double>(nearest, exact.distances(chosen[j], v));
      if (nearest > best * (1 + 1e-6)) best = nearest, arg = v;
    }
    EXPECT_EQ(chosen[l], arg) << "landmark " << l;
  }
  EXPECT_EQ(maxmin_landmarks(graph, 20, 7), chosen);  // seeded: repeatable
  EXPECT_NE(maxmin_landmarks(graph, 20, 8)[0], chosen[0]);
}

TEST(LandmarkIsomap, AllPointsAsLandmarksIsClassicalMds) {
  const Roll roll = swiss_roll_paths(4, 70, 8);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  const GeodesicResult exact = geodesic_distances(graph);
  MdsOptions mds;
  mds.dims = 2;
  const MdsResult classical = classical_mds(exact.distances, mds);
  LandmarkOptions lo;
  lo.landmarks = static_cast<int>(graph.vertex_count());
  const LandmarkResult landmark = landmark_isomap(graph, lo, mds);
  ASSERT_EQ(landmark.summary.status, EigenSolverStatus::converged);
  EXPECT_LT(relative_difference(landmark.eigenvalues, classical.eigenvalues), 1e-8);
  // The landmark rows are textbook double Dijkstra, the exact matrix float with seeds
  // rounded (geodesics.hpp: ≤ 2.3e-7 relative): the embeddings differ by that much.
  EXPECT_LT(relative_difference(landmark.embedding, classical.embedding), 1e-6);
  EXPECT_EQ(landmark.weights,
            Eigen::VectorXd::Constant(graph.vertex_count(), 1.0 / static_cast<double>(graph.vertex_count())));
}

TEST(LandmarkIsomap, VoronoiWeightsAreTheShareOfPointsNearestEachLandmark) {
  const Roll roll = swiss_roll_paths(5, 60, 12);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  MdsOptions mds;
  mds.dims = 2;
  LandmarkOptions lo;
  lo.landmarks = 25;
  const LandmarkResult r = landmark_isomap(graph, lo, mds);
  ASSERT_EQ(r.summary.status, EigenSolverStatus::converged);
  ASSERT_EQ(r.weights.size(), 25);
  // Brute force from the returned distances: the nearest landmark, first on ties.
  Eigen::VectorXd count = Eigen::VectorXd::Zero(25);
  for (Eigen::Index a = 0; a < graph.vertex_count(); ++a) {
    Eigen::Index best = 0;
    for (Eigen::Index l = 1; l < 25; ++l) {
      if (r.landmark_distances(l, a) < r.landmark_distances(best, a)) best = l;
    }
    count[best] += 1;
  }
  EXPECT_EQ(r.weights, count / static_cast<double>(graph.vertex_count()));
  EXPECT_DOUBLE_EQ(r.weights.sum(), 1.0);
  EXPECT_GT(r.weights.minCoeff(), 0.0);                         // max–min: each landmark owns at least itself
  EXPECT_GT(r.weights.maxCoeff(), 1.5 * r.weights.minCoeff());  // cells differ: not 1/m in disguise
  lo.weights = LandmarkWeights::uniform;
  const LandmarkResult u = landmark_isomap(graph, lo, mds);
  EXPECT_EQ(u.weights, Eigen::VectorXd::Constant(25, 1.0 / 25));
  EXPECT_EQ(u.landmarks, r.landmarks);
  EXPECT_GT(relative_difference(u.embedding, r.embedding), 1e-6);
}

TEST(LandmarkIsomap, IdenticalBytesForOneAndTwoThreads) {
  const Roll roll = swiss_roll_paths(8, 100, 13);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  MdsOptions mds;
  mds.dims = 2;
  LandmarkOptions lo;
  lo.landmarks = 60;
  LandmarkResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = landmark_isomap(graph, lo, mds);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = landmark_isomap(graph, lo, mds);
  }
  ASSERT_EQ(one.embedding.size(), two.embedding.size());
  EXPECT_EQ(std::memcmp(one.embedding.data(), two.embedding.data(), sizeof(double) * one.embedding.size()), 0);
  EXPECT_EQ(one.eigenvalues, two.eigenvalues);
  EXPECT_EQ(one.weights, two.weights);
  EXPECT_EQ(one.landmarks, two.landmarks);
}

TEST(LandmarkIsomap, FewLandmarksAgreeWithTheExactEmbedding) {
  // N = 1800 on a swiss roll, sampled about evenly along and across it (spacing ≈ 1).
  // Plain Isomap geodesics are nearly flat: 120 landmarks agree within 0.5 % of the extent
  // (measured 0.09 %; unweighted landmark MDS 0.68 %).
  const Roll roll = swiss_roll_paths(20, 90, 9, 19.0);
  StIsomapOptions o = roll_options();
  o.mode = EmbeddingMode::spatial;
  const StIsomapResult exact = st_isomap(roll.points, roll.starts, o);
  o.geodesic_method = GeodesicMethod::landmark;
  o.landmark.landmarks = 120;
  const StIsomapResult landmark = st_isomap(roll.points, roll.starts, o);
  ASSERT_EQ(landmark.summary.status, StIsomapStatus::ok) << landmark.summary.message;
  EXPECT_EQ(landmark.summary.geodesic_method, GeodesicMethod::landmark);
  EXPECT_EQ(landmark.summary.landmarks, 120);
  const double residual = procrustes_residual(landmark.embedding, exact.embedding);
  RecordProperty("procrustes_residual_spatial", std::to_string(residual));
  EXPECT_LT(residual, 0.005);
  // The eigenvalues estimate the exact method's (N × the weighted landmark problem's).
  EXPECT_LT(relative_difference(landmark.eigenvalues, exact.eigenvalues), 0.02);
}

TEST(LandmarkIsomap, StGraphIsTheExactMethodsAndVoronoiWeightsMeetTwoPercent) {
  // With CTN (c_ctn = 100 pulls the sequences' common temporal neighbours together) the
  // geodesics are far from flat and max–min landmarks, spread evenly in geodesic distance,
  // are not spread like the points: unweighted landmark MDS is off by 4.7 % of the extent at
  // m = 120 (3.3 % at 240, 1.9 % at 480 of 1800); weighted by their Voronoi cells, 0.03 %
  // at m = 120 and 0.005 % at 480 (measured).
  const Roll roll = swiss_roll_paths(20, 90, 9, 19.0);
  StIsomapOptions o = roll_options();
  const StIsomapResult exact = st_isomap(roll.points, roll.starts, o);
  o.geodesic_method = GeodesicMethod::landmark;
  for (int m : {120, 480}) {
    o.landmark.landmarks = m;
    o.landmark.weights = LandmarkWeights::voronoi;
    const StIsomapResult landmark = st_isomap(roll.points, roll.starts, o);
    ASSERT_EQ(landmark.summary.status, StIsomapStatus::ok) << landmark.summary.message;
    // WTN and CTN went into the same graph before any shortest path.
    EXPECT_EQ(landmark.summary.ctn_pairs, exact.summary.ctn_pairs);
    EXPECT_EQ(landmark.summary.wtn_edges, exact.summary.wtn_edges);
    EXPECT_EQ(landmark.summary.graph_edges, exact.summary.graph_edges);
    const double residual = procrustes_residual(landmark.embedding, exact.embedding);
    RecordProperty("procrustes_residual_st_m" + std::to_string(m), std::to_string(residual));
    EXPECT_LT(residual, 0.002) << "m = " << m;
    o.landmark.weights = LandmarkWeights::uniform;
    const double unweighted = procrustes_residual(st_isomap(roll.points, roll.starts, o).embedding, exact.embedding);
    EXPECT_GT(unweighted, 0.015) << "m = " << m;  // the failure the weights remove
  }
}

TEST(LandmarkIsomap, HoursScaleBoundOnTheBenchData) {
  // Issue #9's measurement: perf/bench_hours's data (80 trajectories of 100 samples, spacing
  // ≈ 1 along and across, mode st), N = 8000, m = 500: Procrustes residual ≤ 2 % of the extent.
  // Measured 0.005 % (unweighted landmark MDS: 4.4 %).
  const Roll roll = swiss_roll_paths(80, 100, 1, 88.5 * 79 / 99);
  StIsomapOptions o = roll_options();
  o.residual_variance = false;
  const StIsomapResult exact = st_isomap(roll.points, roll.starts, o);
  ASSERT_EQ(exact.summary.status, StIsomapStatus::ok) << exact.summary.message;
  o.geodesic_method = GeodesicMethod::landmark;
  o.landmark.landmarks = 500;
  const StIsomapResult landmark = st_isomap(roll.points, roll.starts, o);
  ASSERT_EQ(landmark.summary.status, StIsomapStatus::ok) << landmark.summary.message;
  const double residual = procrustes_residual(landmark.embedding, exact.embedding);
  RecordProperty("procrustes_residual_n8000_m500", std::to_string(residual));
  EXPECT_LT(residual, 0.02);
}

TEST(IncrementalGeodesics, AppendedSequencesEqualAFullRecompute) {
  const Roll all = swiss_roll_paths(11, 90, 10);
  const Eigen::Index n_old = 10 * 90;
  Roll old;
  old.points = all.points.topRows(n_old);
  old.starts.assign(all.starts.begin(), all.starts.end() - 1);
  const StIsomapOptions o = roll_options();
  const NeighborhoodGraph old_graph = roll_graph(old, o);
  const NeighborhoodGraph new_graph = roll_graph(all, o);
  const GeodesicResult old_exact = geodesic_distances(old_graph);
  const GeodesicResult full = geodesic_distances(new_graph);
  MemoryGeodesicStore old_store(n_old);
  old_store.write_rows(0, old_exact.distances);
  MemoryGeodesicStore out(new_graph.vertex_count());
  const IncrementalGeodesicResult inc = incremental_geodesic_distances(old_graph, old_store, new_graph, out);
  ASSERT_EQ(inc.status, GeodesicStatus::ok) << inc.message;
  EXPECT_EQ(inc.new_sources, 90);
  EXPECT_EQ(inc.updated_sources + inc.recomputed_sources, n_old);
  const Eigen::ArrayXXf diff = (out.matrix() - full.distances).array().abs();
  const Eigen::ArrayXXf scale = full.distances.array().max(1e-30f);
  EXPECT_LT((diff / scale).maxCoeff(), 1e-6);

  // Eigenvectors from the old embedding, against a cold full solve.
  MdsOptions mds;
  mds.dims = 2;
  const MdsResult old_embedding = classical_mds(old_exact.distances, mds);
  const MdsResult cold = classical_mds(full.distances, mds);
  RecordProperty("cold_products", std::to_string(cold.summary.matrix_vector_products));
  // The incremental path's solver: block Lanczos from the old embedding.
  const WarmMdsResult block = warm_classical_mds(out.matrix(), mds, old_embedding.embedding);
  ASSERT_EQ(block.mds.summary.status, EigenSolverStatus::converged);
  EXPECT_FALSE(block.fell_back);
  EXPECT_LT(relative_difference(block.mds.embedding, cold.embedding), 1e-6);
  RecordProperty("subspace_passes", std::to_string(block.passes));
}

TEST(IncrementalGeodesics, NoNewPointsAndNoChangeReproducesTheRows) {
  const Roll roll = swiss_roll_paths(3, 50, 11);
  const NeighborhoodGraph graph = roll_graph(roll, roll_options());
  const GeodesicResult exact = geodesic_distances(graph);
  MemoryGeodesicStore old_store(graph.vertex_count()), out(graph.vertex_count());
  old_store.write_rows(0, exact.distances);
  const IncrementalGeodesicResult inc = incremental_geodesic_distances(graph, old_store, graph, out);
  EXPECT_EQ(inc.recomputed_sources, 0);
  EXPECT_EQ(inc.shortened_entries, 0);
  EXPECT_EQ(inc.raised_edges + inc.lowered_edges, 0);
  EXPECT_EQ((out.matrix().array() != exact.distances.array()).count(), 0);
}

}  // namespace
}  // namespace mv
