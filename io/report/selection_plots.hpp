#pragma once
// The evidence of a label-free choice (derive.auto) as SVG: for one pass, the geodesic
// stability over k, the residual variance over dimensions and the label-free scores over
// the relative separation, each with the chosen value marked.

#include <string>

#include "io/report/report_model.hpp"

namespace mv::io::report {

/// id "selection-primitives" or "selection-behaviors"; a note when the session has no
/// selection (derived without auto).
std::string selection_svg(const SessionReport& session, bool behaviors);

}  // namespace mv::io::report
