// The block product against the single-vector operator, and the warm-started subspace
// iteration against answers known in closed form (a grid, whose classical MDS is its own
// centred coordinates) and against the cold Lanczos solve; its fallback; identical bytes for
// one and two threads.

#include "engine/manifold/warm_mds.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <random>

#include "engine/manifold/internal/block_product.hpp"

namespace mv {
namespace {

/// Euclidean distances of `points` (one per row) as floats.
GeodesicMatrix euclidean(const Eigen::MatrixXd& points) {
  const Eigen::Index n = points.rows();
  GeodesicMatrix d(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) d(i, j) = static_cast<float>((points.row(i) - points.row(j)).norm());
  }
  return d;
}

/// A width × height grid, spacing 1 across and 0.6 up, row by row (the last rows last).
Eigen::MatrixXd grid(int width, int height) {
  Eigen::MatrixXd p(width * height, 2);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) p.row(r * width + c) << c, 0.6 * r;
  }
  return p;
}

Eigen::MatrixXd random_points(Eigen::Index n, Eigen::Index dims, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd p(n, dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index c = 0; c < dims; ++c) p(i, c) = normal(rng) * (1.0 + static_cast<double>(c));
  }
  return p;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(MdsBlockProduct, EqualsTheSingleVectorOperatorColumnByColumn) {
  for (const Eigen::Index n : {Eigen::Index{300}, Eigen::Index{1100}}) {
    const GeodesicMatrix d = euclidean(random_points(n, 3, 5));
    const DoubleCentredSquaredDistances single(d);
    const internal::BlockDoubleCentredSquaredDistances block(d);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    for (Eigen::Index b = 1; b <= internal::BlockDoubleCentredSquaredDistances::kMaxColumns; ++b) {
      internal::RowBlock x(n, b), y;
      for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = value(rng);
      block.apply(x, y);
      for (Eigen::Index c = 0; c < b; ++c) {
        const Eigen::VectorXd column = x.col(c);
        Eigen::VectorXd expected(n);
        single.perform_op(column.data(), expected.data());
        EXPECT_LT((y.col(c) - expected).norm() / expected.norm(), 1e-12)
            << "n " << n << ", b " << b << ", column " << c;
      }
    }
  }
}

TEST(WarmMds, GridFromItsOldRowsGivesItsCentredCoordinates) {
  // Classical MDS of a grid's Euclidean distances is the centred grid itself (up to signs):
  // eigenvalues Σ(x − x̄)² and Σ(y − ȳ)². Old: the first 18 of 20 rows of a 30 × 20 grid.
  const Eigen::MatrixXd all = grid(30, 20);
  const Eigen::MatrixXd old_points = all.topRows(30 * 18);
  MdsOptions options;
  options.dims = 2;
  const MdsResult old_mds = classical_mds(euclidean(old_points), options);
  ASSERT_EQ(old_mds.summary.status, EigenSolverStatus::converged);
  const GeodesicMatrix d = euclidean(all);
  const WarmMdsResult warm = warm_classical_mds(d, options, old_mds.embedding);
  ASSERT_EQ(warm.mds.summary.status, EigenSolverStatus::converged) << warm.mds.summary.message;
  EXPECT_FALSE(warm.fell_back);
  EXPECT_LE(warm.passes, 10);
  const Eigen::MatrixXd centred = all.rowwise() - all.colwise().mean();
  EXPECT_NEAR(warm.mds.eigenvalues[0], centred.col(0).squaredNorm(), 1e-4 * centred.col(0).squaredNorm());
  EXPECT_NEAR(warm.mds.eigenvalues[1], centred.col(1).squaredNorm(), 1e-4 * centred.col(1).squaredNorm());
  for (int m = 0; m < 2; ++m) {
    const double sign = warm.mds.embedding.col(m).dot(centred.col(m)) > 0 ? 1.0 : -1.0;
    EXPECT_LT(relative_difference(sign * warm.mds.embedding.col(m), centred.col(m)), 1e-5) << m;
  }
  // Against the cold solve column by column up to sign: on a grid the largest-magnitude
  // entry that fixes the sign is a tie among corners, decided by rounding.
  const MdsResult cold = classical_mds(d, options);
  for (int m = 0; m < 2; ++m) {
    const double sign = warm.mds.embedding.col(m).dot(cold.embedding.col(m)) > 0 ? 1.0 : -1.0;
    EXPECT_LT(relative_difference(sign * warm.mds.embedding.col(m), cold.embedding.col(m)), 1e-8) << m;
  }
}

TEST(WarmMds, AgreesWithTheColdSolveOnAnIndefiniteMatrix) {
  // Distances of points in 4-D (spreads 8, 6, 1, 0.5) perturbed by up to 10 %: B has
  // negative eigenvalues, the case where the warm solve must rely on its Ritz ordering,
  // not magnitude.
  Eigen::MatrixXd points = random_points(700, 4, 9);
  points.col(0) *= 8.0;
  points.col(1) *= 3.0;
  points.col(2) *= 1.0 / 3.0;
  points.col(3) *= 1.0 / 8.0;
  GeodesicMatrix d = euclidean(points);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0.9f, 1.1f);
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < d.cols(); ++j) d(j, i) = d(i, j) *= noise(rng);
  }
  MdsOptions options;
  options.dims = 2;
  const MdsResult cold = classical_mds(d, options);
  // The previous embedding: the cold one of the first 680 points' block.
  const GeodesicMatrix old_block = d.topLeftCorner(680, 680);
  const MdsResult old_mds = classical_mds(old_block, options);
  const WarmMdsResult warm = warm_classical_mds(d, options, old_mds.embedding);
  ASSERT_EQ(warm.mds.summary.status, EigenSolverStatus::converged) << warm.mds.summary.message;
  EXPECT_FALSE(warm.fell_back);
  EXPECT_LT(relative_difference(warm.mds.embedding, cold.embedding), 1e-7);
  EXPECT_LT((warm.mds.eigenvalues - cold.eigenvalues).norm() / cold.eigenvalues.norm(), 1e-10);
}

/// n random 3-D points, the first n_old of them embedded earlier in 2 dimensions: the
/// distances of all, the options, and that earlier solution.
struct Appended {
  GeodesicMatrix distances;
  MdsOptions options;
  MdsResult old_mds;
};
Appended appended_points(Eigen::Index n, Eigen::Index n_old, unsigned seed) {
  const Eigen::MatrixXd points = random_points(n, 3, seed);
  Appended a;
  a.distances = euclidean(points);
  a.options.dims = 2;
  a.old_mds = classical_mds(euclidean(points.topRows(n_old)), a.options);
  return a;
}

TEST(WarmMds, StreamedFromAStoreEqualsInMemory) {
  const auto [d, options, old_mds] = appended_points(900, 870, 13);
  MemoryGeodesicStore store(d.rows());
  store.write_rows(0, d);
  const WarmMdsResult in_memory = warm_classical_mds(d, options, old_mds.embedding);
  const WarmMdsResult streamed = warm_streamed_classical_mds(store, options, old_mds.embedding);
  ASSERT_FALSE(streamed.fell_back) << streamed.mds.summary.message;
  EXPECT_LT(relative_difference(streamed.mds.embedding, in_memory.mds.embedding), 1e-9);
  EXPECT_LT(relative_difference(streamed.mds.embedding, classical_mds(d, options).embedding), 1e-8);
}

TEST(WarmMds, FallsBackToTheColdSolveWhenPassesRunOut) {
  const GeodesicMatrix d = euclidean(random_points(200, 3, 4));
  MdsOptions options;
  options.dims = 2;
  WarmMdsOptions warm_options;
  warm_options.max_passes = 1;
  const WarmMdsResult warm = warm_classical_mds(d, options, Eigen::MatrixXd::Zero(200, 2), warm_options);
  EXPECT_TRUE(warm.fell_back);
  EXPECT_EQ(warm.passes, 1);
  const MdsResult cold = classical_mds(d, options);
  EXPECT_EQ(warm.mds.summary.status, EigenSolverStatus::converged);
  EXPECT_EQ(warm.mds.embedding, cold.embedding);
}

/// `d` in an append's layout: its first n_old rows' block and its last rows.
AppendedGeodesicStore append_layout(const GeodesicMatrix& d, Eigen::Index n_old) {
  AppendedGeodesicStore store(d.topLeftCorner(n_old, n_old));
  store.appended_rows() = d.bottomRows(d.rows() - n_old);
  return store;
}

TEST(MdsBlockProduct, OverAnAppendLayoutEqualsTheWholeMatrix) {
  const GeodesicMatrix d = euclidean(random_points(300, 3, 17));
  const AppendedGeodesicStore store = append_layout(d, 283);
  const internal::BlockDoubleCentredSquaredDistances whole(d), parts(store);
  ASSERT_EQ(parts.rows(), 300);
  for (const Eigen::Index b : {3, 4, 8}) {
    internal::RowBlock x(300, b), y_whole, y_parts;
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = std::sin(0.37 * static_cast<double>(i));
    whole.apply(x, y_whole);
    parts.apply(x, y_parts);
    EXPECT_LT(relative_difference(y_parts, y_whole), 1e-13) << b << " columns";
    internal::RowBlock y_one;
    {
      const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
      parts.apply(x, y_one);
    }
    EXPECT_EQ(std::memcmp(y_one.data(), y_parts.data(), sizeof(double) * static_cast<size_t>(y_one.size())), 0) << b;
  }
}

TEST(WarmMds, OverAnAppendLayoutEqualsTheWholeMatrix) {
  const auto [d, options, old_mds] = appended_points(900, 870, 19);
  const AppendedGeodesicStore store = append_layout(d, 870);
  const WarmMdsResult whole = warm_classical_mds(d, options, old_mds.embedding);
  const WarmMdsResult parts = warm_classical_mds(store, options, old_mds.embedding);
  ASSERT_FALSE(parts.fell_back) << parts.mds.summary.message;
  EXPECT_EQ(parts.passes, whole.passes);
  EXPECT_LT(relative_difference(parts.mds.embedding, whole.mds.embedding), 1e-9);
  EXPECT_LT(relative_difference(parts.mds.embedding, classical_mds(d, options).embedding), 1e-8);
}

TEST(WarmMds, IdenticalBytesForOneAndTwoThreads) {
  const auto [d, options, old_mds] = appended_points(1200, 1150, 11);
  WarmMdsResult one, two;
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = warm_classical_mds(d, options, old_mds.embedding);
  }
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    two = warm_classical_mds(d, options, old_mds.embedding);
  }
  ASSERT_FALSE(one.fell_back);
  EXPECT_EQ(one.passes, two.passes);
  EXPECT_EQ(std::memcmp(one.mds.embedding.data(), two.mds.embedding.data(),
                        sizeof(double) * static_cast<size_t>(one.mds.embedding.size())),
            0);
}

}  // namespace
}  // namespace mv
