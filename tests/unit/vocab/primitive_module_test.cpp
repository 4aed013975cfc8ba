#include "engine/vocab/primitive_module.hpp"

#include <gtest/gtest.h>

namespace mv {
namespace {

TEST(SamplePoints, AreConvexCombinationsOfExemplars) {
  Eigen::MatrixXd coords(4, 2);
  coords << 0, 0, 1, 0, 0, 1, 1, 1;
  const Eigen::MatrixXd points = sample_points(coords, 500, 42);
  for (Eigen::Index s = 0; s < points.rows(); ++s) {
    EXPECT_GE(points(s, 0), 0.0);
    EXPECT_LE(points(s, 0), 1.0);
    EXPECT_GE(points(s, 1), 0.0);
    EXPECT_LE(points(s, 1), 1.0);
  }
  // Spread over the region, not piled at the centroid: some samples near each corner half.
  EXPECT_GT((points.col(0).array() < 0.3).count(), 20);
  EXPECT_GT((points.col(0).array() > 0.7).count(), 20);
  EXPECT_TRUE(sample_points(coords, 50, 42) == points.topRows(50));  // seeded and prefix-stable
  EXPECT_FALSE(sample_points(coords, 50, 43) == points.topRows(50));
}

TEST(SamplePoints, OneExemplarIsSampledAtItself) {
  Eigen::MatrixXd coords(1, 3);
  coords << 1, 2, 3;
  const Eigen::MatrixXd points = sample_points(coords, 5, 1);
  for (Eigen::Index s = 0; s < 5; ++s) EXPECT_TRUE(points.row(s) == coords.row(0));
}

TEST(BuildPrimitiveModules, GroupsExemplarsAndInterpolatesDurations) {
  Eigen::MatrixXd embedding(5, 1);
  embedding << 0, 10, 1, 11, 2;
  const std::vector<int> primitive_of = {0, 1, 0, 1, 0};
  Eigen::MatrixXf vectors(5, 4);
  vectors << 0, 0, 0, 0, 9, 9, 9, 9, 1, 1, 1, 1, 8, 8, 8, 8, 2, 2, 2, 2;
  PrimitiveSamplingOptions o;
  o.samples = 30;
  const std::vector<PrimitiveModule> m =
      build_primitive_modules(embedding, primitive_of, 2, vectors, {0.5, 1.0, 0.7, 1.2, 0.9}, o);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].exemplars, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(m[1].exemplars, (std::vector<int>{1, 3}));
  for (Eigen::Index s = 0; s < 30; ++s) {
    EXPECT_GE(m[0].samples(s, 0), 0.0f);
    EXPECT_LE(m[0].samples(s, 0), 2.0f);
    EXPECT_GE(m[1].sample_durations_s[s], 1.0 - 1e-12);
    EXPECT_LE(m[1].sample_durations_s[s], 1.2 + 1e-12);
  }
}

}  // namespace
}  // namespace mv
