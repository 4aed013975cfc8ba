#pragma once
// Sweep-and-prune clustering (paper, sections 4.2-4.3): a box of side `sep` is centred on
// every embedded point; two points are linked when their boxes overlap in every dimension,
// i.e. when their Chebyshev distance is < sep; the clusters (feature groups) are the
// connected components. The number of clusters is not given, it falls out of `sep`.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mv {

/// How the separating distance `sep` is obtained.
enum class SeparationMode {
  /// sep = relative_separation * RMS radius of the embedding (the default). An embedding's
  /// scale varies between trials (about six-fold on the CMU sample at identical parameters),
  /// so an absolute distance copied from one trial to another merges or shatters its groups.
  relative,
  /// sep = absolute_separation, in embedding units.
  absolute,
};

/// "relative" / "absolute"; round-trips with separation_mode_from_string.
std::string_view to_string(SeparationMode mode);
/// Parses the spelling of to_string; std::nullopt for anything else.
std::optional<SeparationMode> separation_mode_from_string(std::string_view name);

struct SweepAndPruneOptions {
  /// Which of the two fields below defines sep.
  SeparationMode mode = SeparationMode::relative;
  /// Fraction of the embedding's RMS radius sqrt(mean_i |x_i - centroid|^2) used as sep in
  /// relative mode; > 0 and finite. 0.02 is the reference reading for primitives on 86_01
  /// (behaviors used 0.05). Larger values merge more points into fewer groups.
  double relative_separation = 0.02;
  /// sep in embedding units in absolute mode; > 0 and finite. Unused (and unchecked) in
  /// relative mode, where the default 0 means "not set".
  double absolute_separation = 0.0;

  /// Empty when valid, otherwise "field = value; violated: condition" (Ceres style).
  std::string Validate() const;
};

/// Result of one clustering: a label per point plus what happened.
struct Clustering {
  /// Cluster of each point, 0 .. cluster_count-1, numbered by first temporal appearance:
  /// label[0] == 0 and every new cluster met while walking the points in order gets the
  /// next number. The same input therefore always yields the same labels.
  std::vector<int> label;
  int cluster_count = 0;
  /// Number of points in each cluster, indexed by label.
  std::vector<int> cluster_sizes;
  /// The sep actually used, in embedding units (equal to absolute_separation in absolute mode).
  double separation_used = 0.0;
  /// RMS radius of the points around their centroid (computed in both modes).
  double embedding_scale = 0.0;
  /// Dimension swept (the one with the fewest overlapping intervals; ties by index), -1 if
  /// nothing was swept (fewer than two points, or all points coincident).
  int sweep_dimension = -1;
  /// Pairs whose intervals overlap in the sweep dimension, each tested in the other dimensions.
  std::int64_t candidate_pairs = 0;
  /// Pairs whose boxes overlap in every dimension (edges of the linkage graph).
  std::int64_t overlapping_pairs = 0;

  /// Number of clusters holding exactly one point.
  int singleton_count() const;
};

/// Clusters the rows of `points` (one point per row, rows in temporal order, at least one
/// column, every coordinate finite). Throws std::invalid_argument on invalid options or input.
///
/// Cost O(D N log N + P D): every dimension is sorted once and its overlapping intervals are
/// counted with two pointers; the dimension with the fewest (P) is swept and each candidate
/// pair is pruned against the remaining dimensions; components by union-find. Boxes all have
/// side sep, so sorting interval end points is sorting the coordinates, and the sweep tests
/// the coordinate difference x_j - x_i < sep exactly as the definition does (no rounding of
/// x +- sep/2): a pair at distance exactly sep is not linked.
///
/// When the embedding has zero scale (one point, or all points identical) relative mode gives
/// sep = 0; the points then all coincide and form one cluster (the limit of any sep > 0).
Clustering cluster_sweep_and_prune(const Eigen::MatrixXd& points, const SweepAndPruneOptions& options = {});

/// A Clustering of given labels (0 .. count-1, numbered by first appearance) with their
/// sizes; no separation, no sweep.
Clustering clustering_of_labels(std::vector<int> label, int count);

/// sqrt(mean over rows of the squared distance to the mean row); 0 for no rows.
double embedding_rms_radius(const Eigen::MatrixXd& points);

}  // namespace mv
