#include "engine/vocab/primitive_module.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXf sample = sample_trajectory(m[0], s);
    EXPECT_GE(sample[0], 0.0f);
    EXPECT_LE(sample[0], 2.0f);
    EXPECT_GE(m[1].sample_durations_s[s], 1.0 - 1e-12);
    EXPECT_LE(m[1].sample_durations_s[s], 1.2 + 1e-12);
    // Every value of a primitive-0 sample is the same weighted mean (the vectors are constant rows).
    EXPECT_EQ(sample.minCoeff(), sample.maxCoeff());
  }
  EXPECT_THROW(sample_trajectory(m[0], 30), std::out_of_range);
}

// A sample mixed on demand is the Shepard interpolation at its sample point (computed by
// the interpolator, independently of the stored weights), and the seam reader returns the
// same floats as the whole trajectory.
TEST(SampleTrajectory, IsTheShepardInterpolationAtTheSamplePoint) {
  Eigen::MatrixXd embedding(6, 2);
  embedding << 0, 0, 1, 0, 0, 1, 5, 5, 1, 1, 6, 5;
  const std::vector<int> primitive_of = {0, 0, 0, 1, 0, 1};
  Eigen::MatrixXf vectors(6, 6);  // 3 frames × 2 DOFs
  for (Eigen::Index i = 0; i < 6; ++i) {
    for (Eigen::Index c = 0; c < 6; ++c) vectors(i, c) = static_cast<float>(std::sin(1.7 * i + 0.3 * c) * 40.0);
  }
  PrimitiveSamplingOptions o;
  o.samples = 25;
  o.shepard.power = 3.0;
  const std::vector<PrimitiveModule> m =
      build_primitive_modules(embedding, primitive_of, 2, vectors, std::vector<double>(6, 1.0), o);
  for (const PrimitiveModule& module : m) {
    const ShepardInterpolator shepard(module.exemplar_coordinates, module.exemplar_vectors, o.shepard);
    const Eigen::MatrixXf starts = sample_values(module, 0, 2);
    const Eigen::MatrixXf ends = sample_values(module, 4, 2);
    for (int s = 0; s < module.sample_count(); ++s) {
      const Eigen::VectorXf trajectory = sample_trajectory(module, s);
      EXPECT_TRUE(trajectory == shepard.interpolate(module.sample_coordinates.row(s).transpose()));
      EXPECT_NEAR(module.sample_weights.row(s).sum(), 1.0, 1e-12);
      EXPECT_TRUE(starts.row(s) == trajectory.head(2).transpose());
      EXPECT_TRUE(ends.row(s) == trajectory.tail(2).transpose());
    }
  }
}

}  // namespace
}  // namespace mv
