#include "engine/eval/clustering_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mv {
namespace {

TEST(ContingencyTable, CountsWithSortedDistinctLabels) {
  const std::vector<int> reference = {7, -2, 7, 7, 3, -2};
  const std::vector<int> clusters = {1, 1, 0, 1, 9, 9};
  const ContingencyTable table = contingency_table(reference, clusters);
  EXPECT_EQ(table.classes, (std::vector<int>{-2, 3, 7}));
  EXPECT_EQ(table.clusters, (std::vector<int>{0, 1, 9}));
  Eigen::Matrix<std::int64_t, 3, 3> expected;
  expected << 0, 1, 1,  // class -2
      0, 0, 1,          // class 3
      1, 2, 0;          // class 7
  EXPECT_EQ(table.counts, expected);
  EXPECT_EQ(table.item_count(), 6);
  EXPECT_EQ(table.class_sizes(), (Eigen::Matrix<std::int64_t, 3, 1>(2, 1, 3)));
  EXPECT_EQ(table.cluster_sizes(), (Eigen::Matrix<std::int64_t, 3, 1>(1, 3, 2)));
  EXPECT_EQ(singleton_cluster_count(table), 1);

  EXPECT_THROW(contingency_table(std::vector<int>{1, 2}, std::vector<int>{1}), std::invalid_argument);
  EXPECT_THROW(contingency_table(std::vector<int>{}, std::vector<int>{}), std::invalid_argument);
}

TEST(ClusteringMetrics, HandComputedSixItems) {
  // Classes {0,0,0 | 1,1,1}, clusters {0,0 | 1,1 | 2,2}: cluster 1 straddles both classes.
  const std::vector<int> reference = {0, 0, 0, 1, 1, 1};
  const std::vector<int> clusters = {0, 0, 1, 1, 2, 2};
  const ClusteringAgreement agreement = compare_clusterings(reference, clusters);
  EXPECT_DOUBLE_EQ(agreement.purity, 5.0 / 6.0);
  // Each cluster of 2 is pure with probability 2 C(3,2) / C(6,2) = 2/5: E[max] = 7/5;
  // three clusters: 21/5 of 6 items.
  EXPECT_NEAR(agreement.chance_purity, 0.7, 1e-15);
  // Pairs: together in both 2, expected 6 * 3 / 15 = 1.2, mean of the totals 4.5.
  EXPECT_NEAR(agreement.adjusted_rand_index, (2.0 - 1.2) / (4.5 - 1.2), 1e-15);
  // I = 2 * (2/6 log 2 + 1/6 log 1) nats; H(reference) = log 2; H(clusters) = log 3.
  const double mi = 2.0 * (2.0 / 6.0) * std::log(2.0);
  EXPECT_NEAR(agreement.normalized_mutual_information, mi / (0.5 * (std::log(2.0) + std::log(3.0))), 1e-15);
  EXPECT_EQ(agreement.class_count, 2);
  EXPECT_EQ(agreement.cluster_count, 3);
  EXPECT_EQ(agreement.singleton_clusters, 0);
  EXPECT_EQ(agreement.item_count, 6);
}

TEST(ClusteringMetrics, HandComputedFourItemsWithZeroAri) {
  // Classes {0,0 | 1,1}, clusters {0,0,0 | 1}: together in both 1 pair, expected 2 * 3 / 6.
  const ContingencyTable table = contingency_table(std::vector<int>{0, 0, 1, 1}, std::vector<int>{0, 0, 0, 1});
  EXPECT_NEAR(adjusted_rand_index(table), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(purity(table), 3.0 / 4.0);
  EXPECT_EQ(singleton_cluster_count(table), 1);
  const double mi = 0.5 * std::log(4.0 / 3.0) + 0.25 * std::log(2.0 / 3.0) + 0.25 * std::log(2.0);
  const double h_clusters = -(0.75 * std::log(0.75) + 0.25 * std::log(0.25));
  EXPECT_NEAR(normalized_mutual_information(table), mi / (0.5 * (std::log(2.0) + h_clusters)), 1e-15);
  // Cluster of 3 from {2, 2}: max is always 2. Singleton: 1. (2 + 1) / 4.
  EXPECT_NEAR(chance_purity(table), 0.75, 1e-15);
}

TEST(ClusteringMetrics, LimitCases) {
  const std::vector<int> reference = {0, 0, 1, 1, 2};
  // Perfect up to renaming.
  const ClusteringAgreement renamed = compare_clusterings(reference, std::vector<int>{5, 5, 3, 3, 9});
  EXPECT_NEAR(renamed.normalized_mutual_information, 1.0, 1e-15);
  EXPECT_EQ(renamed.adjusted_rand_index, 1.0);
  EXPECT_EQ(renamed.purity, 1.0);
  // All items in one cluster: no information; purity is the largest class share.
  const ClusteringAgreement one = compare_clusterings(reference, std::vector<int>(5, 0));
  EXPECT_EQ(one.normalized_mutual_information, 0.0);
  EXPECT_EQ(one.adjusted_rand_index, 0.0);
  EXPECT_DOUBLE_EQ(one.purity, 0.4);
  EXPECT_DOUBLE_EQ(one.chance_purity, 0.4);  // nothing to permute
  // All singletons: purity 1 and chance purity 1 -- why purity alone rewards singletons.
  const ClusteringAgreement singles = compare_clusterings(reference, std::vector<int>{0, 1, 2, 3, 4});
  EXPECT_EQ(singles.purity, 1.0);
  EXPECT_EQ(singles.chance_purity, 1.0);
  EXPECT_EQ(singles.singleton_clusters, 5);
  // Neither labeling splits the data.
  const ClusteringAgreement both = compare_clusterings(std::vector<int>(4, 1), std::vector<int>(4, 2));
  EXPECT_EQ(both.normalized_mutual_information, 1.0);
  EXPECT_EQ(both.adjusted_rand_index, 1.0);
}

// Mean purity over every distinct arrangement of the reference labels (each arrangement of
// a multiset stands for the same number of permutations, so this is the exact expectation).
double enumerated_chance_purity(std::vector<int> reference, const std::vector<int>& clusters) {
  std::sort(reference.begin(), reference.end());
  double sum = 0.0;
  long count = 0;
  do {
    sum += purity(contingency_table(reference, clusters));
    ++count;
  } while (std::next_permutation(reference.begin(), reference.end()));
  return sum / static_cast<double>(count);
}

TEST(ChancePurity, EqualsTheMeanOverAllPermutations) {
  {
    const std::vector<int> reference = {0, 0, 0, 1, 1, 1, 2, 2};  // 560 arrangements
    const std::vector<int> clusters = {0, 0, 0, 1, 1, 2, 2, 3};
    EXPECT_NEAR(chance_purity(contingency_table(reference, clusters)), enumerated_chance_purity(reference, clusters),
                1e-13);
  }
  {
    const std::vector<int> reference = {3, 3, 3, 3, 1, 1, 1, 0, 0, 8};  // 12,600 arrangements
    const std::vector<int> clusters = {0, 0, 0, 0, 0, 1, 1, 1, 2, 2};
    EXPECT_NEAR(chance_purity(contingency_table(reference, clusters)), enumerated_chance_purity(reference, clusters),
                1e-13);
  }
}

TEST(ChancePurity, AgreesWithSeededPermutationsOnALargerSet) {
  // 600 items, 5 classes, clusters from 1 to 150 items; Monte Carlo within 5 standard errors.
  std::mt19937_64 rng(42);
  std::vector<int> reference(600), clusters(600);
  for (int i = 0; i < 600; ++i) reference[i] = static_cast<int>(rng() % 5 == 0 ? 4 : rng() % 4);
  int next = 0, cluster = 0;
  for (int size : {150, 120, 90, 60, 60, 40, 30, 20, 10, 10, 5, 3, 1, 1}) {
    for (int k = 0; k < size; ++k) clusters[next++] = cluster;
    ++cluster;
  }
  ASSERT_EQ(next, 600);
  const double exact = chance_purity(contingency_table(reference, clusters));
  std::vector<int> shuffled = reference;
  const int trials = 2000;
  double sum = 0.0, sum_squares = 0.0;
  for (int t = 0; t < trials; ++t) {
    for (std::size_t i = shuffled.size() - 1; i > 0; --i) {  // Fisher-Yates, portable
      std::swap(shuffled[i], shuffled[rng() % (i + 1)]);
    }
    const double value = purity(contingency_table(shuffled, clusters));
    sum += value;
    sum_squares += value * value;
  }
  const double mean = sum / trials;
  const double standard_error = std::sqrt((sum_squares / trials - mean * mean) / trials);
  EXPECT_NEAR(exact, mean, 5 * standard_error + 1e-12);
  EXPECT_GT(standard_error, 0.0);
  EXPECT_LT(exact, purity(contingency_table(reference, clusters)) + 0.05);
}

// --- agreement with scikit-learn 1.2.1 (fixture written by tests/tools/make_metric_fixtures.py)

struct FixtureCase {
  std::string name;
  std::vector<int> reference, clusters;
  double nmi = 0, ari = 0, purity = 0;
  std::optional<double> chance_purity;
};

std::vector<int> read_ints(std::istringstream& line, std::size_t n) {
  std::vector<int> values(n);
  for (int& v : values) line >> v;
  return values;
}

std::vector<FixtureCase> read_fixture() {
  std::ifstream file(std::string(MV_TEST_DATA_DIR) + "/eval/clustering_metrics.txt");
  if (!file) throw std::runtime_error("cannot open tests/data/eval/clustering_metrics.txt");
  std::vector<FixtureCase> cases;
  std::string text;
  std::size_t n = 0;
  while (std::getline(file, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream line(text);
    std::string key;
    line >> key;
    if (key == "case") {
      cases.emplace_back();
      line >> cases.back().name >> n;
      continue;
    }
    FixtureCase& c = cases.back();
    if (key == "reference") c.reference = read_ints(line, n);
    if (key == "clusters") c.clusters = read_ints(line, n);
    std::string value;
    line >> value;
    if (key == "nmi") c.nmi = std::stod(value);
    if (key == "ari") c.ari = std::stod(value);
    if (key == "purity") c.purity = std::stod(value);
    if (key == "chance_purity" && value != "none") c.chance_purity = std::stod(value);
  }
  return cases;
}

TEST(ClusteringMetrics, AgreeWithScikitLearn) {
  const std::vector<FixtureCase> cases = read_fixture();
  ASSERT_EQ(cases.size(), 10u);
  for (const FixtureCase& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(c.reference.size(), c.clusters.size());
    const ClusteringAgreement agreement = compare_clusterings(c.reference, c.clusters);
    EXPECT_NEAR(agreement.normalized_mutual_information, c.nmi, 1e-12);
    EXPECT_NEAR(agreement.adjusted_rand_index, c.ari, 1e-12);
    EXPECT_NEAR(agreement.purity, c.purity, 1e-12);
    if (c.chance_purity) {
      EXPECT_NEAR(agreement.chance_purity, *c.chance_purity, 1e-12);
    }
  }
}

}  // namespace
}  // namespace mv
