#pragma once
// Behaviors as regimes in time: what a person does for a while (jog, squat, punch) shows in
// the statistics of consecutive segments more than in any one segment's curve. The segments'
// whole-body statistics (segment/segment_statistics.hpp) are standardised and embedded (PCA
// by default; ST-Isomap or Isomap on request), each point is averaged with its temporal
// neighbours, and k-means groups them, with the number of behaviors chosen by the mean
// silhouette. No label and no number of actions is given.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/cluster/k_means.hpp"
#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/manifold/st_isomap.hpp"

namespace mv {

struct RegimeOptions {
  /// How the standardised statistics are embedded: PCA to 15 dimensions (capped by the
  /// segments and the statistics).
  StIsomapOptions embedding = [] {
    StIsomapOptions o;
    o.mode = EmbeddingMode::pca;
    o.dims = 15;
    o.k = 8;
    o.join_components = true;
    return o;
  }();
  /// Statistics of rotation channels whose standard deviation over the segments stays below
  /// this (degrees) are left out: joints that barely move carry noise, which standardising
  /// would raise to the weight of a moving limb.
  double min_angle_spread_deg = 1.0;
  /// Each embedded segment is averaged with this many neighbours either side in its stream.
  int context_segments = 1;
  /// Range of the number of behaviors tried (capped at segments − 1).
  int min_behaviors = 2;
  int max_behaviors = 12;
  /// Silhouettes are computed over at most this many segments (evenly spaced), against all.
  int silhouette_sample = 2000;
  KMeansOptions k_means;
  std::string Validate() const;
};

/// The columns of `x` scaled to zero mean and unit standard deviation (divisor N), leaving out
/// constant columns and those with `is_angle` set whose standard deviation is below
/// `min_angle_spread_deg`. At least one column remains (zeros when every column is left out).
Eigen::MatrixXd standardized_columns(const Eigen::MatrixXd& x, const std::vector<std::uint8_t>& is_angle,
                                     double min_angle_spread_deg);

/// Row i replaced by the mean of rows i − c .. i + c of the same stream (`stream_of`).
Eigen::MatrixXd temporal_context(const Eigen::MatrixXd& points, const std::vector<int>& stream_of,
                                 int context_segments);

struct RegimeChoice {
  Clustering clustering;
  /// Numbers of behaviors tried and the mean silhouette of each.
  std::vector<int> counts_tried;
  std::vector<double> silhouettes;
};

/// k-means for every count in the options' range; the count with the highest mean silhouette
/// wins (ties: the smaller). Fewer than 3 points, or points that all coincide, give one
/// behavior. Labels are numbered by first temporal appearance.
RegimeChoice choose_regimes(const Eigen::MatrixXd& points, const RegimeOptions& options);

}  // namespace mv
