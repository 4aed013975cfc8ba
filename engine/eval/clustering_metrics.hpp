#pragma once
// Agreement between a derived clustering and reference labels (method-notes, Metrics):
// purity beside chance purity and the number of singleton clusters (plain purity rewards
// singletons), normalised mutual information and the adjusted Rand index.
// Labels are arbitrary ints; only equality matters.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace mv {

/// Counts of items per (reference class, cluster).
struct ContingencyTable {
  /// Distinct reference labels, ascending (rows).
  std::vector<int> classes;
  /// Distinct cluster labels, ascending (columns).
  std::vector<int> clusters;
  /// counts(i, j) = items of class classes[i] in cluster clusters[j].
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> counts;

  std::int64_t item_count() const { return counts.sum(); }
  /// Items per class (row sums).
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> class_sizes() const;
  /// Items per cluster (column sums).
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> cluster_sizes() const;
};

/// Throws std::invalid_argument when the sizes differ or there are no items.
ContingencyTable contingency_table(std::span<const int> reference, std::span<const int> clusters);

/// (1/N) sum over clusters of the cluster's largest class count: the fraction of items
/// that belong to their cluster's majority class. 1 for all-singleton clusters.
double purity(const ContingencyTable& table);

/// Expected purity when the reference labels are permuted at random over the items, keeping
/// the cluster sizes (equivalently: every size-preserving assignment of items to clusters
/// equally likely). Computed exactly in expectation, not sampled: by linearity it is the sum
/// over clusters of E[max_i n_i], where the class counts n_i of a cluster of size m follow the
/// multivariate hypergeometric law; E[max] = sum_s P(max > s), and P(max <= s) comes from a
/// dynamic programme over classes (conditional hypergeometric draws). Probabilities below
/// 1e-30 are dropped and terms within 1e-17 of 0 or 1 at either end of the sum are taken as
/// such; the rest is floating point (agrees with exact rationals to ~4e-14 at N = 1000).
/// Time grows about as m^2 per cluster: ~0.2 s for four clusters of 1000 items over 6 classes.
double chance_purity(const ContingencyTable& table);

/// Mutual information over the arithmetic mean of the two entropies, natural log; the
/// conventions of scikit-learn's normalized_mutual_info_score (1.2): 1 when both labelings
/// have a single label, 0 when exactly one of them does (or the information is 0).
double normalized_mutual_information(const ContingencyTable& table);

/// Hubert & Arabie's adjusted Rand index from the pair-confusion counts, as scikit-learn's
/// adjusted_rand_score (1.2): 1 when no pair is split by one labeling and joined by the other.
double adjusted_rand_index(const ContingencyTable& table);

/// Clusters holding exactly one item.
int singleton_cluster_count(const ContingencyTable& table);

/// Everything above for one comparison.
struct ClusteringAgreement {
  std::int64_t item_count = 0;
  int class_count = 0;
  int cluster_count = 0;
  int singleton_clusters = 0;
  double purity = 0.0;
  double chance_purity = 0.0;
  double normalized_mutual_information = 0.0;
  double adjusted_rand_index = 0.0;
};

/// Compares `clusters` against `reference` item by item (equal sizes, at least one item).
ClusteringAgreement compare_clusterings(std::span<const int> reference, std::span<const int> clusters);

}  // namespace mv
