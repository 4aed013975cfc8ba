// The out-of-sample extension on designed inputs: points on a straight line, where geodesics
// are exact Euclidean distances and Isomap's 1-D embedding is the centred arc coordinate, so
// a new point's coordinate is known in closed form; embedded points map back onto
// themselves; the CTN reduction applies only when a new point's successor is a neighbour of
// its neighbour's successor.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/out_of_sample.hpp"
#include "engine/manifold/st_isomap.hpp"

namespace mv {
namespace {

/// n points along a line through R^3 at arc positions t_i = i·h (i = 0..n−1).
PointMatrix line_points(const Eigen::VectorXd& t) {
  const Eigen::RowVector3d direction = Eigen::RowVector3d(1.0, 2.0, -2.0) / 3.0;
  const Eigen::RowVector3d origin(0.5, -1.0, 4.0);
  PointMatrix p(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) p.row(i) = origin + t[i] * direction;
  return p;
}

struct Line {
  Eigen::VectorXd t;
  PointMatrix points;
  StIsomapResult result;
  NeighborhoodGraph graph;
};

Line embedded_line(Eigen::Index n, EmbeddingMode mode) {
  Line line;
  line.t = Eigen::VectorXd::LinSpaced(n, 0.0, 0.25 * static_cast<double>(n - 1));
  line.points = line_points(line.t);
  StIsomapOptions o;
  o.mode = mode;
  o.k = 2;
  o.dims = 1;
  StIsomapResult step1;
  line.graph = st_isomap_graph(line.points, {}, o, step1);
  line.result = st_isomap(line.points, {}, o);
  EXPECT_EQ(line.result.summary.status, StIsomapStatus::ok);
  return line;
}

TEST(EmbeddingExtension, NewPointsOnALineLandAtTheirCentredArcCoordinate) {
  Line line = embedded_line(40, EmbeddingMode::spatial);
  const double mean_t = line.t.mean();
  // Isomap's coordinate is ±(t − mean t); the sign is the embedding's.
  const double sign = line.result.embedding(0, 0) < 0 ? 1.0 : -1.0;
  for (Eigen::Index i = 0; i < line.t.size(); ++i) {
    ASSERT_NEAR(line.result.embedding(i, 0), sign * (line.t[i] - mean_t), 1e-9);
  }
  const EmbeddingExtension extension(line.points, SequenceLayout(line.points.rows()), line.graph,
                                     line.result.embedding);
  const Eigen::VectorXd new_t = (Eigen::VectorXd(4) << 0.1, 3.33, 5.0, 9.7).finished();
  const std::vector<PlacedPoint> placed = extension.place(line_points(new_t), {.k = 2, .c_ctn = 1.0});
  ASSERT_EQ(placed.size(), 4u);
  for (Eigen::Index i = 0; i < new_t.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(placed[static_cast<size_t>(i)].coordinates[0], sign * (new_t[i] - mean_t), 1e-6);
    // The nearest embedded point is the closest grid position.
    const Eigen::Index grid = static_cast<Eigen::Index>(std::lround(new_t[i] / 0.25));
    EXPECT_EQ(placed[static_cast<size_t>(i)].nearest, grid);
    EXPECT_NEAR(placed[static_cast<size_t>(i)].nearest_distance, std::abs(new_t[i] - 0.25 * static_cast<double>(grid)),
                1e-12);
  }
}

TEST(EmbeddingExtension, EmbeddedPointsMapOntoThemselves) {
  for (const EmbeddingMode mode : {EmbeddingMode::spatial, EmbeddingMode::st}) {
    SCOPED_TRACE(std::string(to_string(mode)));
    // A noisy curve, not a line: the embedding is not exact, the map back still is.
    const Eigen::Index n = 60;
    PointMatrix p(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double s = 0.1 * static_cast<double>(i);
      p.row(i) << std::cos(s), std::sin(s), 0.05 * std::sin(7.0 * s);
    }
    StIsomapOptions o;
    o.mode = mode;
    o.k = 4;
    o.dims = 2;
    o.join_components = true;
    StIsomapResult step1;
    const NeighborhoodGraph graph = st_isomap_graph(p, {}, o, step1);
    const StIsomapResult r = st_isomap(p, {}, o);
    ASSERT_EQ(r.summary.status, StIsomapStatus::ok);
    const EmbeddingExtension extension(p, SequenceLayout(n), graph, r.embedding);
    // Every other point alone (no successor, so no CTN test).
    for (Eigen::Index i = 0; i < n; i += 7) {
      const std::vector<PlacedPoint> placed = extension.place(p.middleRows(i, 1), {.k = 4, .c_ctn = 100.0});
      EXPECT_EQ(placed[0].nearest, i);
      EXPECT_EQ(placed[0].nearest_distance, 0.0);
      const double extent = r.embedding.cwiseAbs().maxCoeff();
      EXPECT_LT((placed[0].coordinates - r.embedding.row(i)).norm(), 1e-6 * extent) << i;
    }
  }
}

TEST(EmbeddingExtension, CtnReductionNeedsTheSuccessorsToBeNeighbours) {
  Line line = embedded_line(30, EmbeddingMode::spatial);
  const EmbeddingExtension extension(line.points, SequenceLayout(line.points.rows()), line.graph,
                                     line.result.embedding);
  // A new sequence moving along the line like the embedded one: x_t near point 10 + 2t, its
  // successor near 12 + 2t ... with k = 3 the neighbours {9, 10, 11} of x_0 have successors
  // {10, 11, 12}, of which 11 and 12 are neighbours of x_1 = near 12: two CTN edges.
  const Eigen::VectorXd along = (Eigen::VectorXd(3) << 2.5, 3.0, 3.5).finished();
  const std::vector<PlacedPoint> placed = extension.place(line_points(along), {.k = 3, .c_ctn = 100.0});
  EXPECT_EQ(placed[0].ctn_edges, 2);
  EXPECT_EQ(placed[1].ctn_edges, 2);
  EXPECT_EQ(placed[2].ctn_edges, 0) << "the last point has no successor";
  // Jumping across the line: no common successors.
  const Eigen::VectorXd jumping = (Eigen::VectorXd(2) << 1.0, 6.0).finished();
  EXPECT_EQ(extension.place(line_points(jumping), {.k = 3, .c_ctn = 100.0})[0].ctn_edges, 0);
}

TEST(EmbeddingExtension, RejectsInconsistentInput) {
  Line line = embedded_line(20, EmbeddingMode::spatial);
  EXPECT_THROW(EmbeddingExtension(line.points, SequenceLayout(19), line.graph, line.result.embedding),
               std::invalid_argument);
  const EmbeddingExtension extension(line.points, SequenceLayout(20), line.graph, line.result.embedding);
  EXPECT_THROW(extension.place(PointMatrix::Zero(1, 2), {}), std::invalid_argument);
  EXPECT_THROW(extension.place(line.points.topRows(1), {.k = 0, .c_ctn = 1.0}), std::invalid_argument);
  EXPECT_THROW(extension.place(line.points.topRows(1), {.k = 2, .c_ctn = 0.5}), std::invalid_argument);
}

TEST(GeodesicRows, MatchTheAllPairsMatrixAndTheMeanSquaredDistances) {
  Line line = embedded_line(25, EmbeddingMode::spatial);
  const GeodesicResult all = geodesic_distances(line.graph);
  ASSERT_EQ(all.status, GeodesicStatus::ok);
  const GeodesicMatrix rows = geodesic_rows(line.graph, {3, 17, 3});
  ASSERT_EQ(rows.rows(), 3);
  for (Eigen::Index j = 0; j < 25; ++j) {
    EXPECT_FLOAT_EQ(rows(0, j), all.distances(3, j));
    EXPECT_FLOAT_EQ(rows(1, j), all.distances(17, j));
    EXPECT_EQ(rows(2, j), rows(0, j));
  }
  const Eigen::VectorXd mean = mean_squared_geodesics(line.graph);
  for (Eigen::Index i = 0; i < 25; ++i) {
    // On a line with spacing h: mean_j (h·|i − j|)².
    double expected = 0;
    for (Eigen::Index j = 0; j < 25; ++j) expected += std::pow(0.25 * static_cast<double>(i - j), 2);
    EXPECT_NEAR(mean[i], expected / 25.0, 1e-9) << i;
  }
  EXPECT_THROW(geodesic_rows(line.graph, {25}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
