#pragma once
// Label-free scores of a clustering of segments in their order of performance.
//
// How well it follows the order: the modularity
// (Newman) of the chain graph that links each segment to the next one of its stream. A
// behavior is a set of primitives performed in sequence, so consecutive segments should
// share it; modularity subtracts what the same cluster sizes share at random, so one
// cluster for everything and one per segment both score about 0.

#include <span>

namespace mv {

/// `label[i]` is segment i's cluster, `stream_of[i]` its stream (non-decreasing; segments i
/// and i + 1 are linked when they are of one stream). Equal sizes; 0 when no link exists.
/// In [-1/2, 1).
double sequence_modularity(std::span<const int> label, std::span<const int> stream_of);

/// How well a clustering predicts what follows, without labels: the adjusted Rand index
/// between the clusters of linked segments and those of their successors (segments of one
/// primitive followed by segments of one primitive, CTN's idea at the level of clusters).
/// 0 when no link exists or every cluster is a singleton (which predicts nothing, yet
/// agrees perfectly with its successors' singletons).
double successor_agreement(std::span<const int> label, std::span<const int> stream_of);

}  // namespace mv
