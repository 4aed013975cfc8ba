#pragma once
// Out-of-sample classification: the segments of a new take placed in a vocabulary's
// primitive embedding (out_of_sample.hpp) and assigned to the primitive with the nearest
// exemplar there, with the runner-up and a confidence.

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/out_of_sample.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv {

struct PrimitiveAssignment {
  int primitive = -1;
  /// Embedding distance to the nearest exemplar of `primitive`.
  double distance = 0.0;
  /// The nearest other primitive (-1 when the vocabulary has one) and its distance.
  int runner_up = -1;
  double runner_up_distance = 0.0;
  /// 1 − distance / runner_up_distance: 0 when both are as near, 1 on an exemplar; 1 with
  /// a single primitive.
  double confidence = 1.0;
  PlacedPoint placement;
};

/// The extension of a derived vocabulary's primitive embedding (`embedding1`): its
/// neighbourhood graph rebuilt from `segments` with the options it was derived with (the
/// first pass of `options`). Throws std::invalid_argument when the embedding does not match
/// the segments, or the first pass used the phase-space metric (a new segment has no
/// velocity there) or PCA.
EmbeddingExtension primitive_extension(const SegmentSet& segments, const Eigen::MatrixXd& embedding1,
                                       const VocabularyOptions& options);

/// Assigns every row of `segments` (one new take, in temporal order). `primitive_of`: the
/// primitive of each embedded point of `extension`, in [0, primitive_count). Throws
/// std::invalid_argument on inconsistent sizes.
std::vector<PrimitiveAssignment> classify_segments(const EmbeddingExtension& extension,
                                                   const std::vector<int>& primitive_of, int primitive_count,
                                                   const PointMatrix& segments, const ExtensionOptions& options);

}  // namespace mv
