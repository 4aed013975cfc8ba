#pragma once
// Primitive motion modules (paper §4.2): each primitive feature group becomes a module
// that can produce new motions of its kind. Exemplars are the group's segments with
// their embedding coordinates; new motions are Shepard interpolations at points inside
// the group's embedded region. A module keeps the sample points and their Shepard
// weights; a sample's joint-angle trajectory is mixed from the exemplars when asked for.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/vocab/shepard.hpp"

namespace mv {

struct PrimitiveSamplingOptions {
  /// New motions sampled per primitive (paper: 200).
  int samples = 200;
  ShepardOptions shepard;
  /// Seed of the sample points; each primitive draws from its own derived generator, so
  /// the result does not depend on thread count or order.
  std::uint64_t seed = 1;
  std::string Validate() const;
};

struct PrimitiveModule {
  /// Segment indices (session order) of the exemplars, increasing.
  std::vector<int> exemplars;
  /// Exemplars' coordinates in the primitive embedding (m × d).
  Eigen::MatrixXd exemplar_coordinates;
  /// Exemplars' segment vectors (m × V), frame-major.
  Eigen::MatrixXf exemplar_vectors;
  /// Points of the embedding where samples were taken (samples × d).
  Eigen::MatrixXd sample_coordinates;
  /// Shepard weights of the exemplars at each sample point (samples × m; each row is
  /// non-negative and sums to 1). A sample's trajectory is its row mixed over
  /// `exemplar_vectors`; it is made on demand (sample_trajectory), never stored: 200
  /// samples of every primitive would be ~200 × the session's segment data.
  Eigen::MatrixXd sample_weights;
  /// Exemplars' durations in their streams, seconds.
  Eigen::VectorXd exemplar_durations_s;
  /// Each sample's duration: the exemplars' durations under the same Shepard weights.
  Eigen::VectorXd sample_durations_s;

  int sample_count() const { return static_cast<int>(sample_weights.rows()); }
};

/// Sample `sample`'s interpolated motion (V values, frame-major like the segment vectors):
/// Σ_e sample_weights(sample, e) · exemplar_vectors.row(e), accumulated in double.
/// Throws std::out_of_range for a sample outside [0, sample_count()).
Eigen::VectorXf sample_trajectory(const PrimitiveModule& module, int sample);

/// How many samples differ: the distinct rows of sample_weights. A one-exemplar primitive has
/// one, however many samples it holds (each is the exemplar).
int distinct_sample_count(const PrimitiveModule& module);

/// Values [first, first + count) of every sample's trajectory (samples × count), by the
/// same arithmetic as sample_trajectory (so bit-identical to its entries): the start or end
/// posture of every sample without making whole samples.
Eigen::MatrixXf sample_values(const PrimitiveModule& module, Eigen::Index first, Eigen::Index count);

/// Where a primitive is sampled: a random convex combination (Dirichlet(1,1,1) weights) of
/// up to three distinct exemplars drawn at random. Mixing a few exemplars, rather than
/// all of them, keeps samples spread over the group's region instead of piling up at its
/// centroid. A one-exemplar primitive is sampled at its exemplar.
Eigen::MatrixXd sample_points(const Eigen::MatrixXd& exemplar_coordinates, int samples, std::uint64_t seed);

/// One module per primitive label 0..primitive_count-1 (parallel, deterministic): exemplars,
/// sample points, their Shepard weights and durations.
/// `embedding`: N × d; `primitive_of`: N labels; `segment_vectors`: N × V; `durations_s`: N.
std::vector<PrimitiveModule> build_primitive_modules(const Eigen::MatrixXd& embedding,
                                                     const std::vector<int>& primitive_of, int primitive_count,
                                                     const Eigen::MatrixXf& segment_vectors,
                                                     const std::vector<double>& durations_s,
                                                     const PrimitiveSamplingOptions& options);

}  // namespace mv
