#pragma once
// The report's figures as SVG text, from a SessionReport. Each root <svg> carries an id
// the pages link to and the browser test looks for.

#include <string>

#include "io/report/report_model.hpp"

namespace mv::io::report {

/// Segments over each stream's time axis, one row per stream, coloured by primitive
/// (`by_behavior` false; id "timeline-primitive") or by behavior ("timeline-behavior").
std::string timeline_svg(const SessionReport& session, bool by_behavior);

/// First embedding (dimensions 1 and 2) with lines between temporally consecutive
/// segments of a stream (paper Fig. 4 top left). id "embedding-links".
std::string embedding_links_svg(const SessionReport& session);

/// First embedding coloured by primitive with each primitive's bounding box (paper Fig. 4
/// top right). id "primitive-clusters".
std::string primitive_clusters_svg(const SessionReport& session);

/// Behaviors drawn above their component primitives, joined by lines (paper Fig. 4
/// bottom left). id "behavior-hierarchy".
std::string behavior_hierarchy_svg(const SessionReport& session);

/// Left and right hand paths (root frame, frontal projection) of a primitive's exemplars
/// and interpolated samples (paper Fig. 3). id "hands-p<primitive>".
std::string hand_paths_svg(const SessionReport& session, int primitive);

/// Transition graph of a behavior's components with probabilities. id "transitions-b<behavior>".
std::string transition_graph_svg(const SessionReport& session, int behavior);

}  // namespace mv::io::report
