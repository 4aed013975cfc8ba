#include "engine/cluster/k_means.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "engine/numeric/random.hpp"

namespace mv {
namespace {

// Three tight blobs far apart, visited in the order B, A, C, A, B, ...
Eigen::MatrixXd blobs(std::vector<int>& truth) {
  const Eigen::RowVector2d centres[3] = {{0.0, 0.0}, {10.0, 0.0}, {0.0, 10.0}};
  const int order[] = {1, 0, 2, 0, 1, 2, 2, 0, 1, 1, 0, 2};
  std::mt19937_64 rng(7);
  auto noise = [](std::mt19937_64& r) { return 0.1 * standard_normal(r); };
  Eigen::MatrixXd x(12 * 5, 2);
  truth.clear();
  for (int i = 0; i < x.rows(); ++i) {
    const int b = order[i / 5];
    const double dx = noise(rng);
    const double dy = noise(rng);
    x.row(i) = centres[b] + Eigen::RowVector2d(dx, dy);
    truth.push_back(b);
  }
  return x;
}

TEST(KMeans, FindsSeparatedBlobsNumberedByFirstAppearance) {
  std::vector<int> truth;
  const Eigen::MatrixXd x = blobs(truth);
  const KMeansResult r = k_means(x, 3);
  // Blob 1 appears first, then 0, then 2: labels 0, 1, 2 in that order.
  const int renumber[3] = {1, 0, 2};
  ASSERT_EQ(r.label.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_EQ(r.label[i], renumber[truth[i]]) << i;
  double inertia = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) inertia += (x.row(i) - r.centres.row(r.label[i])).squaredNorm();
  EXPECT_NEAR(r.inertia, inertia, 1e-9 * inertia);
  // Each centre is its members' mean.
  for (int c = 0; c < 3; ++c) {
    Eigen::RowVector2d sum = Eigen::RowVector2d::Zero();
    int count = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      if (r.label[i] == c) {
        sum += x.row(i);
        ++count;
      }
    }
    EXPECT_LT((r.centres.row(c) - sum / count).norm(), 1e-12);
  }
}

TEST(KMeans, SameSeedSameResultAndOnePointPerClusterCostsNothing) {
  std::vector<int> truth;
  const Eigen::MatrixXd x = blobs(truth);
  KMeansOptions o;
  o.seed = 42;
  const KMeansResult a = k_means(x, 5, o), b = k_means(x, 5, o);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.inertia, b.inertia);
  const KMeansResult all = k_means(x.topRows(6), 6);
  EXPECT_EQ(all.inertia, 0.0);
  EXPECT_EQ(all.label, (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(KMeans, RepeatedPointsGiveFewerClustersThanAsked) {
  // Two distinct points, three clusters asked: a cluster stays empty and is not returned.
  Eigen::MatrixXd x(5, 1);
  x << 0, 0, 0, 5, 5;
  const KMeansResult r = k_means(x, 3);
  EXPECT_EQ(r.label, (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_EQ(r.centres.rows(), 2);
  EXPECT_EQ(r.inertia, 0.0);
}

TEST(KMeans, RejectsBadArguments) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 2);
  EXPECT_THROW(k_means(x, 0), std::invalid_argument);
  EXPECT_THROW(k_means(x, 5), std::invalid_argument);
  KMeansOptions o;
  o.restarts = 0;
  EXPECT_THROW(k_means(x, 2, o), std::invalid_argument);
  Eigen::MatrixXd bad = x;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(k_means(bad, 2), std::invalid_argument);
}

TEST(Silhouette, HandComputedOnALine) {
  // {0, 1} and {10, 11}: a = 1 for every point; b = 10.5 for the outer points, 9.5 for the inner.
  Eigen::MatrixXd x(4, 1);
  x << 0, 1, 10, 11;
  const double expected = (2 * (10.5 - 1) / 10.5 + 2 * (9.5 - 1) / 9.5) / 4;
  EXPECT_NEAR(mean_silhouette(x, {0, 0, 1, 1}), expected, 1e-15);
  // Over a sample of rows: the mean of those rows' values only.
  EXPECT_NEAR(mean_silhouette(x, {0, 0, 1, 1}, {0, 3}), (10.5 - 1) / 10.5, 1e-15);
  // A point alone in its cluster counts 0: {0}, {1, 10, 11}.
  const double a1 = (9 + 10) / 2.0, b1 = 1.0;
  const double a10 = (9 + 1) / 2.0, b10 = 10.0;
  const double a11 = (10 + 1) / 2.0, b11 = 11.0;
  const double lone = ((b1 - a1) / std::max(a1, b1) + (b10 - a10) / b10 + (b11 - a11) / b11) / 4;
  EXPECT_NEAR(mean_silhouette(x, {0, 1, 1, 1}), lone, 1e-15);
  EXPECT_THROW(mean_silhouette(x, {0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(mean_silhouette(x, {1, 1, 3, 3}, {4}), std::invalid_argument);  // a row outside
  EXPECT_THROW(mean_silhouette(x, {-1, 0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(mean_silhouette(x, {1, 1, 1, 1}), std::invalid_argument);  // one non-empty cluster
}

}  // namespace
}  // namespace mv
