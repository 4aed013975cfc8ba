#pragma once
// Meta-level behaviors as communities of the primitive transition graph: primitives that
// are performed in sequence, found from how often they follow each other rather than from
// a second embedding. The paper's second ST-Isomap pass cannot see frequency — an adjacent
// temporal neighbour shrinks a distance the same whether a transition happens every cycle
// (inside a behavior) or once (between behaviors) — while the transition counts hold it.
//
// The graph: primitives as vertices, W = C + Cᵀ with C the counts of consecutive segments
// (primitive a followed by b in a stream). Communities maximise Newman's modularity
// Q = Σ_c (e_cc − a_c²) (e: W / ΣW, a_c: the weight share of community c), which is the
// sequence modularity (engine/eval/sequence_modularity.hpp) of the segments' behaviors when
// behaviors are unions of primitives. Greedy agglomeration (Clauset, Newman & Moore 2004:
// merge the pair with the largest gain while one gains), then single-primitive moves to the
// community that gains most, until none gains. No parameter; deterministic (ties: the
// lower indices).

#include <Eigen/Core>
#include <vector>

namespace mv {

struct TransitionCommunities {
  /// Community of each primitive, numbered by each community's lowest primitive (primitive
  /// ids follow first temporal appearance, so communities do too). A primitive without
  /// transitions is a community of its own.
  std::vector<int> community_of;
  int community_count = 0;
  /// Modularity of the partition (0 when there are no transitions).
  double modularity = 0.0;
};

/// `counts`: P × P transition counts (row = from, column = to), non-negative.
TransitionCommunities transition_communities(const Eigen::MatrixXi& counts);

/// Newman modularity of `community_of` on the symmetrised counts (0 without transitions).
double transition_modularity(const Eigen::MatrixXi& counts, const std::vector<int>& community_of);

}  // namespace mv
