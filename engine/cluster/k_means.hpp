#pragma once
// k-means (Lloyd's iterations from k-means++ seeds, best of several restarts) and the
// silhouette that chooses k. Used where the number of groups is not given and must come
// from the data (behavior regimes, vocab/regimes.hpp). Deterministic: one seed gives the
// same labels on every machine (engine/numeric/random.hpp), single-threaded.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mv {

struct KMeansOptions {
  /// Independent k-means++ starts; the one with the least within-cluster sum of squares wins.
  int restarts = 10;
  /// Lloyd iterations per start at most (they stop earlier when no label changes).
  int max_iterations = 300;
  /// Seed of the k-means++ draws (restart r uses derived_seed(seed, r)).
  std::uint64_t seed = 1;
  std::string Validate() const;
};

struct KMeansResult {
  /// Cluster of each row, 0 .. k-1, numbered by first appearance in row order.
  std::vector<int> label;
  /// Cluster centres as rows, in label order.
  Eigen::MatrixXd centres;
  /// Sum over rows of the squared distance to their centre.
  double inertia = 0.0;
};

/// k clusters of the rows of `points` (1 <= k <= rows). Throws std::invalid_argument on
/// invalid options, k out of range or non-finite points.
KMeansResult k_means(const Eigen::MatrixXd& points, int k, const KMeansOptions& options = {});

/// Mean silhouette (Rousseeuw 1987) over `sample` rows (every row when empty) of a labelling
/// with at least two clusters: s(i) = (b − a) / max(a, b), a the mean distance to the other
/// members of i's cluster, b the least mean distance to another cluster, both over all rows;
/// 0 for a row alone in its cluster. In [−1, 1]; higher is better separated.
double mean_silhouette(const Eigen::MatrixXd& points, const std::vector<int>& label,
                       const std::vector<int>& sample = {});

}  // namespace mv
