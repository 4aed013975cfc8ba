#pragma once
// What label-free parameter selection (auto_select.hpp) tries and what it found, per pass:
// kept with a vocabulary so that the choice is recorded with its evidence.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mv {

struct AutoSelectOptions {
  /// k tried, ascending. Chosen: the smallest whose graph is connected without joining and
  /// whose geodesics are stable, i.e. correlate with the next candidate's at least at
  /// `geodesic_stability` (Pearson, over the rows of up to `stability_sources` sources).
  std::vector<int> k_candidates = {4, 5, 6, 8, 10, 12, 16, 24};
  double geodesic_stability = 0.99;
  int stability_sources = 200;
  /// Dimensions of the residual-variance curve; the elbow is where one more dimension lowers
  /// the residual variance by less than `elbow_drop` × its value at one dimension (relative,
  /// so that a curve that starts low, as CTN's collapsed embeddings do, still has an elbow).
  int max_dims = 6;
  double elbow_drop = 0.01;
  /// Relative separations tried: `separation_steps` values from min to max, evenly in log.
  double min_separation = 0.004;
  double max_separation = 0.3;
  int separation_steps = 28;
  /// Behavior separation: the one whose clusters best follow the order of performance
  /// (sequence modularity) and survive sampling noise (stability: mean ARI against the same
  /// separation on `perturbed_copies` copies of the segments, each vector moved by Gaussian
  /// noise of `perturbation` × the median nearest-neighbour distance, both passes rerun;
  /// about what capturing at another frame rate moves a segment vector): the largest
  /// modularity × stability^stability_weight. Modularity alone grows with coarser clusters;
  /// the weight keeps a coarse level that only some perturbations reproduce from winning (on
  /// 86_01 at 120 Hz, weight 1 chose it under 1 of 6 noise seeds with 4 copies and 3 of 6
  /// with 8; weight 3 with 8 copies under none).
  ///
  /// The behavior dimension is tried from `min_behavior_dims` up to max_dims. 1-D second
  /// embeddings score high by merging nearly everything (CMU 86_01 at 30 Hz: 4 behaviors, 2
  /// of them singletons, NMI 0.58 against the actions), so the default starts at 2.
  int min_behavior_dims = 2;
  double perturbation = 0.2;
  int perturbed_copies = 8;
  double stability_weight = 3.0;
  std::uint64_t seed = 1;

  std::string Validate() const;
};

/// What one pass's choice was made from.
struct PassSelection {
  std::vector<int> k;           // candidates tried, ascending
  std::vector<int> components;  // graph components at each
  /// Pearson correlation of the geodesics at k[i] with those at k[i + 1] (NaN when either
  /// graph is disconnected; the last entry has no successor and is NaN).
  std::vector<double> geodesic_correlation;
  int chosen_k = 0;
  Eigen::VectorXd residual_variance;  // at 1 .. max_dims dimensions
  /// Behaviors: the best behavior_score at min_behavior_dims, ... max_dims
  /// dimensions (the dimension is chosen with the separation); empty for primitives (the elbow).
  std::vector<double> dims_score;
  int chosen_dims = 0;
  std::vector<double> separations;  // relative separations tried
  std::vector<int> clusters;        // cluster count at each
  /// Behaviors: sequence modularity and stability at each separation. Primitives: agreement
  /// (ARI) of consecutive segments' primitives with their successors' at each separation.
  /// Empty for the other pass.
  std::vector<double> modularity;
  std::vector<double> stability;
  std::vector<double> score;  // behaviors: behavior_score of the two, what was maximised
  std::vector<double> successor_agreement;
  double chosen_separation = 0.0;
  /// The run of separations with the chosen clusters, [first, last] into `separations` (the
  /// separation is its geometric middle); -1 when none (the base separation is kept).
  int plateau_first = -1;
  int plateau_last = -1;
};

struct ParameterSelection {
  PassSelection primitives;
  PassSelection behaviors;
};

}  // namespace mv
