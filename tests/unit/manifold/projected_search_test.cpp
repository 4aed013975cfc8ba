// The projected candidate search (internal/projected_search.hpp) against brute force in
// long double and against the all-pairs search: on motion-like data that lies near a
// low-dimensional subspace (where it prunes), with exact ties, trivial windows across
// sequence breaks, epsilon balls, a large common offset, and isotropic noise (where it
// gives up and the all-pairs search answers).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/manifold/internal/neighbor_search.hpp"
#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

using internal::CandidateSearch;

/// Segments of `frames` × `dofs` sinusoids whose phase, amplitude and offset follow a 3-D
/// latent parameter (like perf/peers' benchmark data), plus small noise.
PointMatrix motion_like(Eigen::Index n, int frames, int dofs, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> freq(static_cast<size_t>(dofs)), w(static_cast<size_t>(9 * dofs));
  for (double& f : freq) f = 0.5 + 1.5 * unit(rng);
  for (double& x : w) x = normal(rng);
  PointMatrix p(n, frames * dofs);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z[3] = {unit(rng), unit(rng), unit(rng)};
    for (int d = 0; d < dofs; ++d) {
      double mix[3] = {0, 0, 0};
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) mix[a] += z[b] * w[static_cast<size_t>((3 * a + b) * dofs + d)];
      }
      const double amplitude = 20.0 + 10.0 * std::tanh(mix[1]);
      const double offset = 15.0 * std::sin(mix[2]);
      for (int f = 0; f < frames; ++f) {
        const double t = f / (frames - 1.0);
        p(i, f * dofs + d) = amplitude * std::sin(2 * M_PI * freq[static_cast<size_t>(d)] * t + 2.0 * mix[0]) + offset +
                             0.05 * normal(rng);
      }
    }
  }
  return p;
}

struct Search {
  Neighborhoods neighborhoods;
  bool projected = false;
};

Search search(const PointMatrix& p, const SequenceLayout& layout, const NeighborhoodOptions& o, CandidateSearch how) {
  Search s;
  s.neighborhoods = internal::find_neighborhoods(p, layout, o, how, &s.projected);
  return s;
}

/// Same neighbours and bit-identical distances from both searches, and the brute-force
/// neighbours (k-nearest: the first k; epsilon: all within epsilon).
void expect_exact(const PointMatrix& p, const SequenceLayout& layout, const NeighborhoodOptions& o,
                  bool expect_projected) {
  const Search projected = search(p, layout, o, CandidateSearch::projected);
  const Search all = search(p, layout, o, CandidateSearch::all_pairs);
  EXPECT_EQ(projected.projected, expect_projected);
  EXPECT_FALSE(all.projected);
  EXPECT_EQ(projected.neighborhoods.offsets, all.neighborhoods.offsets);
  EXPECT_EQ(projected.neighborhoods.indices, all.neighborhoods.indices);
  EXPECT_EQ(projected.neighborhoods.distances, all.neighborhoods.distances);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    auto expected = test::brute_sorted(p, layout, i, o.trivial_window);
    if (o.type == NeighborhoodType::k_nearest) {
      expected.resize(static_cast<size_t>(o.k));
    } else {
      std::erase_if(expected, [&](const auto& e) { return e.first > o.epsilon; });
    }
    const auto got = projected.neighborhoods.neighbors_of(i);
    const auto dist = projected.neighborhoods.distances_of(i);
    ASSERT_EQ(got.size(), expected.size()) << "point " << i;
    for (size_t m = 0; m < got.size(); ++m) {
      ASSERT_EQ(got[m], expected[m].second) << "point " << i << " rank " << m;
      ASSERT_NEAR(dist[m], expected[m].first, 1e-12 * (1 + expected[m].first));
    }
  }
}

TEST(ProjectedSearch, MatchesBruteForceOnMotionLikeData) {
  const PointMatrix p = motion_like(700, 30, 6, 1);
  for (int k : {1, 8, 20}) {
    NeighborhoodOptions o;
    o.k = k;
    expect_exact(p, SequenceLayout(p.rows()), o, true);
  }
}

TEST(ProjectedSearch, LowDimensionalPointsSpanEveryDirection) {
  // Three directions span 3-D data: the bound is the distance up to rounding.
  const PointMatrix p = test::random_points(800, 3, 8);
  NeighborhoodOptions o;
  o.k = 10;
  expect_exact(p, SequenceLayout(p.rows()), o, true);
}

TEST(ProjectedSearch, AutomaticChoiceUsesItForManyHighDimensionalPoints) {
  const PointMatrix p = motion_like(300, 30, 6, 2);
  bool projected = false;
  internal::find_neighborhoods(p, SequenceLayout(p.rows()), {}, CandidateSearch::automatic, &projected);
  EXPECT_TRUE(projected);
  const PointMatrix few = motion_like(200, 30, 6, 2);
  internal::find_neighborhoods(few, SequenceLayout(few.rows()), {}, CandidateSearch::automatic, &projected);
  EXPECT_FALSE(projected);
}

TEST(ProjectedSearch, KeepsExactTiesAndDuplicates) {
  // An integer grid in the first three of 64 coordinates: many equal distances, plus exact
  // duplicates at distance 0. Ties go to the smaller index in both searches.
  PointMatrix p = PointMatrix::Zero(6 * 6 * 6 + 10, 64);
  Eigen::Index r = 0;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 6; ++z) p.row(r++).head(3) << x, y, z;
  for (int d = 0; d < 10; ++d) p.row(r++) = p.row(17 * d);
  NeighborhoodOptions o;
  o.k = 6;
  expect_exact(p, SequenceLayout(p.rows()), o, true);
}

TEST(ProjectedSearch, TrivialWindowAndSequenceBreaks) {
  // A slow walk in a 4-D subspace of 96 coordinates: without the window every point's
  // neighbours would be its own frames.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd mixing(4, 96);
  for (Eigen::Index a = 0; a < mixing.size(); ++a) mixing.data()[a] = normal(rng);
  PointMatrix p(600, 96);
  Eigen::RowVector4d walk = Eigen::RowVector4d::Zero();
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (int c = 0; c < 4; ++c) walk[c] += 0.05 * normal(rng);
    p.row(i) = walk * mixing;
    for (Eigen::Index c = 0; c < p.cols(); ++c) p(i, c) += 1e-3 * normal(rng);
  }
  NeighborhoodOptions o;
  o.k = 6;
  o.trivial_window = 7;
  expect_exact(p, SequenceLayout(p.rows(), {150, 300, 450}), o, true);
}

TEST(ProjectedSearch, EpsilonBallMatchesBruteForce) {
  const PointMatrix p = motion_like(500, 20, 5, 4);
  NeighborhoodOptions o;
  o.type = NeighborhoodType::epsilon_ball;
  // About the distance of a 10th nearest neighbour: a few to a few dozen per point.
  const auto tenth = test::brute_sorted(p, SequenceLayout(p.rows()), 0, 0)[9].first;
  o.epsilon = tenth;
  o.trivial_window = 2;
  expect_exact(p, SequenceLayout(p.rows(), {250}), o, true);
}

TEST(ProjectedSearch, LargeCommonOffset) {
  PointMatrix p = motion_like(400, 20, 5, 5);
  p.array() += 1e4;
  NeighborhoodOptions o;
  o.k = 8;
  expect_exact(p, SequenceLayout(p.rows()), o, true);
}

TEST(ProjectedSearch, GivesUpOnIsotropicNoiseAndAllPairsAnswers) {
  // No subspace holds the points: 16 directions prune almost nothing.
  const PointMatrix p = test::random_points(400, 100, 6);
  NeighborhoodOptions o;
  o.k = 8;
  expect_exact(p, SequenceLayout(p.rows()), o, false);
}

}  // namespace
}  // namespace mv
