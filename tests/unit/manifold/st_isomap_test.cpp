// The facade: the paper's Figure 2 (an S-curve traversed several times), determinism across
// thread counts, the disconnected-graph status and joining, and the options.

#include "engine/manifold/st_isomap.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

/// Figure 2: a point moves along a 3-D "S" and back, `traversals` times, each traversal
/// translated by `offset_in_steps` sampling steps across the S (along y). Arc parameter and
/// traversal of every point are returned too; the same arc samples are used every time, so
/// points with equal arc values correspond.
struct SCurveTrajectory {
  PointMatrix points;
  std::vector<double> arc;
  std::vector<double> traversal;
};

SCurveTrajectory s_curve_trajectory(int samples, int traversals, double offset_in_steps) {
  auto at = [](double s) {
    const double t = 3.0 * std::numbers::pi * (s - 0.5);
    return Eigen::RowVector3d(std::sin(t), 0.0, (t > 0 ? 1.0 : t < 0 ? -1.0 : 0.0) * (std::cos(t) - 1.0));
  };
  double length = 0;
  for (int i = 1; i < samples; ++i) {
    length += (at(double(i) / (samples - 1)) - at(double(i - 1) / (samples - 1))).norm();
  }
  const double step = length / (samples - 1);
  SCurveTrajectory out;
  out.points.resize(samples * traversals, 3);
  for (int m = 0; m < traversals; ++m) {
    for (int i = 0; i < samples; ++i) {
      const int sample = m % 2 == 0 ? i : samples - 1 - i;  // along the S, then back
      const double s = double(sample) / (samples - 1);
      const Eigen::Index row = m * samples + i;
      out.points.row(row) = at(s);
      out.points(row, 1) += m * offset_in_steps * step;
      out.arc.push_back(s);
      out.traversal.push_back(m);
    }
  }
  return out;
}

/// Mean embedding distance between corresponding points (same arc sample) of different
/// traversals.
double mean_corresponding_distance(const Eigen::MatrixXd& y, int samples, int traversals) {
  double sum = 0;
  int count = 0;
  for (int i = 0; i < samples; ++i) {
    for (int a = 0; a < traversals; ++a) {
      for (int b = a + 1; b < traversals; ++b) {
        const Eigen::Index ra = a * samples + (a % 2 == 0 ? i : samples - 1 - i);
        const Eigen::Index rb = b * samples + (b % 2 == 0 ? i : samples - 1 - i);
        sum += (y.row(ra) - y.row(rb)).norm();
        ++count;
      }
    }
  }
  return sum / count;
}

std::vector<double> column(const Eigen::MatrixXd& y, Eigen::Index c) {
  return std::vector<double>(y.col(c).data(), y.col(c).data() + y.rows());
}

TEST(StIsomap, Figure2SpatialUnrollsTheSheetAndStCollapsesTheTraversals) {
  constexpr int kSamples = 200, kTraversals = 4;
  const SCurveTrajectory s = s_curve_trajectory(kSamples, kTraversals, 8.0);

  StIsomapOptions spatial;
  spatial.mode = EmbeddingMode::spatial;
  spatial.k = 20;  // enough to reach the neighbouring traversals, 8 steps away
  const StIsomapResult a = st_isomap(s.points, {}, spatial);
  ASSERT_EQ(a.summary.status, StIsomapStatus::ok) << a.summary.message;

  StIsomapOptions st;
  st.mode = EmbeddingMode::st;
  st.k = 4;
  st.trivial_window = 12;  // nontrivial neighbours: other traversals only
  const StIsomapResult b = st_isomap(s.points, {}, st);
  ASSERT_EQ(b.summary.status, StIsomapStatus::ok) << b.summary.message;
  EXPECT_GT(b.summary.ctn_pairs, 500);
  EXPECT_EQ(b.summary.wtn_edges, kSamples * kTraversals - 1);

  // Spatial: a 2-D sheet, arc along one axis, traversals side by side along the other.
  EXPECT_GE(std::abs(test::spearman(column(a.embedding, 0), s.arc)), 0.99);
  EXPECT_GE(std::abs(test::spearman(column(a.embedding, 1), s.traversal)), 0.9);
  // ST: ordered by arc along dimension 1, traversals collapsed.
  EXPECT_GE(std::abs(test::spearman(column(b.embedding, 0), s.arc)), 0.99);
  const double spatial_gap = mean_corresponding_distance(a.embedding, kSamples, kTraversals);
  const double st_gap = mean_corresponding_distance(b.embedding, kSamples, kTraversals);
  EXPECT_LE(st_gap, 0.02 * test::extent(b.embedding));
  EXPECT_LE(5.0 * st_gap / test::extent(b.embedding), spatial_gap / test::extent(a.embedding));
  // ST-Isomap's first dimension carries (nearly) everything: a 1-manifold.
  EXPECT_LT(b.residual_variance[0], 0.01);
  EXPECT_GT(b.eigenvalues[0], 100 * b.eigenvalues[1]);
}

TEST(StIsomap, IdenticalBytesForOneAndTwoThreads) {
  const SCurveTrajectory s = s_curve_trajectory(150, 4, 8.0);
  StIsomapOptions o;
  o.k = 4;
  o.trivial_window = 12;
  StIsomapResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = st_isomap(s.points, {300}, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = st_isomap(s.points, {300}, o);
  }
  ASSERT_EQ(one.summary.status, StIsomapStatus::ok);
  ASSERT_EQ(one.embedding.size(), two.embedding.size());
  EXPECT_EQ(std::memcmp(one.embedding.data(), two.embedding.data(), sizeof(double) * one.embedding.size()), 0);
  EXPECT_EQ(one.eigenvalues, two.eigenvalues);
  EXPECT_EQ(one.residual_variance, two.residual_variance);
  EXPECT_EQ(one.ctn_pairs, two.ctn_pairs);
  // The break at 300 removes one WTN edge.
  EXPECT_EQ(one.summary.wtn_edges, 600 - 2);
  EXPECT_EQ(one.summary.sequences, 2);
}

TEST(StIsomap, DisconnectedGraphIsAStatusUnlessComponentsAreJoined) {
  PointMatrix p = test::random_points(120, 3, 51);
  p.bottomRows(40).array() += 100.0;  // a far cloud
  StIsomapOptions o;
  o.mode = EmbeddingMode::spatial;
  o.k = 5;
  const StIsomapResult r = st_isomap(p, {}, o);
  EXPECT_EQ(r.summary.status, StIsomapStatus::disconnected_graph);
  EXPECT_EQ(r.summary.graph_components, 2);
  EXPECT_NE(r.summary.message.find("2 connected components (sizes 80, 40)"), std::string::npos) << r.summary.message;
  EXPECT_EQ(r.embedding.size(), 0);
  o.join_components = true;
  const StIsomapResult joined = st_isomap(p, {}, o);
  ASSERT_EQ(joined.summary.status, StIsomapStatus::ok) << joined.summary.message;
  EXPECT_EQ(joined.summary.joining_links, 1);
  EXPECT_EQ(joined.graph_components.count(), 2);  // as found, before joining
  // The two clouds end up far apart along the first dimension.
  const double gap =
      std::abs(joined.embedding.topRows(80).col(0).mean() - joined.embedding.bottomRows(40).col(0).mean());
  EXPECT_GT(gap, 100.0);
}

TEST(StIsomap, PcaModeIsTheLinearBaseline) {
  const SCurveTrajectory s = s_curve_trajectory(100, 2, 4.0);
  StIsomapOptions o;
  o.mode = EmbeddingMode::pca;
  o.dims = 2;
  const StIsomapResult r = st_isomap(s.points, {}, o);
  ASSERT_EQ(r.summary.status, StIsomapStatus::ok);
  EXPECT_EQ(r.embedding.rows(), 200);
  EXPECT_GE(r.eigenvalues[0], r.eigenvalues[1]);
  EXPECT_EQ(r.residual_variance.size(), 2);
  EXPECT_EQ(r.summary.ctn_pairs, -1);  // not an ST run
}

TEST(StIsomapOptions, DefaultsAreValidAndEachBadFieldIsNamed) {
  StIsomapOptions o;
  EXPECT_EQ(o.Validate(), "");
  EXPECT_EQ(o.c_ctn, 100.0);
  EXPECT_EQ(o.c_atn, 1.0);
  o.c_atn = 0;
  EXPECT_NE(o.Validate().find("c_atn = 0; violated"), std::string::npos);
  o = {};
  o.dims = 0;
  EXPECT_EQ(o.Validate(), "dims = 0; violated: dims >= 1");
  o = {};
  o.k = -2;
  EXPECT_EQ(o.Validate(), "k = -2; violated: k >= 1");
  o = {};
  o.metric = DistanceMetric::phase_space;
  o.velocity_weight = 0;
  EXPECT_EQ(o.Validate(), "velocity_weight = 0; violated: 0 < velocity_weight < inf");
  EXPECT_THROW(st_isomap(PointMatrix::Zero(10, 2), {}, o), std::invalid_argument);
  for (auto m : {EmbeddingMode::spatial, EmbeddingMode::st, EmbeddingMode::pca}) {
    EXPECT_EQ(embedding_mode_from_string(to_string(m)), m);
  }
  EXPECT_EQ(std::string(to_string(StIsomapStatus::disconnected_graph)), "disconnected_graph");
  EXPECT_EQ(StIsomapSummary{}.message, "was not called");
}

TEST(StIsomap, PhaseSpaceSeparatesOppositeDirections) {
  // Back and forth along a line: positions coincide, velocities are opposite. In phase space
  // the forward and backward halves are far apart, so a spatial embedding of the phase-space
  // points is not fooled into pairing them.
  PointMatrix p(200, 1);
  for (int i = 0; i < 100; ++i) {
    p(i, 0) = i;
    p(199 - i, 0) = i + 0.25;
  }
  StIsomapOptions o;
  o.mode = EmbeddingMode::spatial;
  o.metric = DistanceMetric::phase_space;
  o.velocity_weight = 50.0;
  o.k = 4;
  o.join_components = true;
  const StIsomapResult r = st_isomap(p, {}, o);
  ASSERT_EQ(r.summary.status, StIsomapStatus::ok) << r.summary.message;
  // Euclidean: every point's neighbours include the other direction's points; phase space:
  // the two directions form two components of the neighbourhood graph.
  EXPECT_EQ(r.graph_components.count(), 2);
  o.metric = DistanceMetric::euclidean;
  EXPECT_EQ(st_isomap(p, {}, o).graph_components.count(), 1);
}

}  // namespace
}  // namespace mv
