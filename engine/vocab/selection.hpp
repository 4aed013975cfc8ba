#pragma once
// What label-free parameter selection (auto_select.hpp) tries and what it found, per pass:
// kept with a vocabulary so that the choice is recorded with its evidence.

#include <Eigen/Core>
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
  /// the residual variance by less than `elbow_drop` (absolute, in [0, 1]).
  int max_dims = 6;
  double elbow_drop = 0.02;
  /// Relative separations tried: `separation_steps` values from min to max, evenly in log.
  double min_separation = 0.004;
  double max_separation = 0.3;
  int separation_steps = 28;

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
  int chosen_dims = 0;
  std::vector<double> separations;  // relative separations tried
  std::vector<int> clusters;        // cluster count at each
  double chosen_separation = 0.0;
  /// The plateau the separation came from, [first, last] into `separations`; -1 when none
  /// (the base separation is kept).
  int plateau_first = -1;
  int plateau_last = -1;
};

struct ParameterSelection {
  PassSelection primitives;
  PassSelection behaviors;
};

}  // namespace mv
