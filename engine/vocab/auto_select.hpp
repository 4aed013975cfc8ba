#pragma once
// Label-free parameter selection for a session's derivation (`derive.auto`), each choice
// with the evidence it was made from (selection.hpp), pass by pass:
//   k           the smallest candidate whose neighbourhood graph is connected without
//               joining (geodesics are undefined across components);
//   dimensions  the residual-variance elbow: the smallest d after which one more dimension
//               lowers the residual variance by less than `elbow_drop`;
//   separation  the geometric middle of the widest plateau of cluster count against the
//               relative separation on a log grid (counts of 1 and of N excluded): the
//               cluster structure most stable against the size of the boxes.
// The behavior pass is chosen the same way on the chosen primitive embedding.

#include <utility>
#include <vector>

#include "engine/vocab/selection.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv {

struct AutoSelection {
  /// `base` with the chosen k, dimensions and separations (auto off).
  VocabularyOptions options;
  ParameterSelection evidence;
};

/// Deterministic. Throws std::invalid_argument on bad options or input, std::runtime_error
/// when an embedding fails.
AutoSelection select_parameters(const SegmentSet& segments, const VocabularyOptions& base);

/// The widest run of equal values in `counts` that are neither 1 nor `all` ([first, last],
/// first on ties); {-1, -1} when there is none.
std::pair<int, int> widest_plateau(const std::vector<int>& counts, int all);

}  // namespace mv
