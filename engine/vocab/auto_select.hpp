#pragma once
// Label-free parameter selection for a session's derivation (`derive.auto`), each choice
// with the evidence it was made from (selection.hpp), pass by pass:
//   k           the smallest candidate whose neighbourhood graph is connected without
//               joining (geodesics are undefined across components);
//   dimensions  the residual-variance elbow: the smallest d after which one more dimension
//               lowers the residual variance by less than `elbow_drop` × its value at d = 1;
// the behavior pass's k and dimensions likewise, on the chosen primitive embedding. Then the
// separations (relative, on a log grid; the chosen one is the geometric middle of the run of
// separations giving the same clusters):
//   behaviors   the largest product of sequence modularity (consecutive segments share a
//               behavior more than chance) and stability^w (ARI against the same separation
//               on perturbed copies of the segments, both passes rerun);
//   primitives  the largest agreement (ARI) between consecutive segments' primitives and
//               their successors' (the order of performance most predictable), among the
//               separations giving more primitives than behaviors.

#include "engine/vocab/selection.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv {

struct AutoSelection {
  /// `base` with the chosen k, dimensions and separations (auto off).
  VocabularyOptions options;
  ParameterSelection evidence;
};

/// What the behavior choice maximises: sequence modularity × stability^stability_weight.
double behavior_score(double modularity, double stability, const AutoSelectOptions& options);

/// Deterministic. Throws std::invalid_argument on bad options or input, std::runtime_error
/// when an embedding fails.
AutoSelection select_parameters(const SegmentSet& segments, const VocabularyOptions& base);

}  // namespace mv
