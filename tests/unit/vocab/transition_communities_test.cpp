// Behaviors as communities of the primitive transition graph, on designed sequences whose
// communities and modularity are known by hand, and against sequence_modularity (an
// independent computation over the segments' chain graph).

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "engine/eval/sequence_modularity.hpp"
#include "engine/vocab/behavior.hpp"
#include "engine/vocab/transition_communities.hpp"

namespace mv {
namespace {

Eigen::MatrixXi counts_of(const std::vector<int>& primitive_of, int primitives) {
  return transition_counts(primitive_of, std::vector<int>(primitive_of.size(), 0), primitives);
}

TEST(TransitionCommunities, TwoAlternationsJoinedOnceAreTwoBehaviors) {
  // (0 1) x 10, then (2 3) x 10: 19 transitions inside each pair, one from 1 to 2.
  std::vector<int> sequence;
  for (int r = 0; r < 10; ++r) sequence.insert(sequence.end(), {0, 1});
  for (int r = 0; r < 10; ++r) sequence.insert(sequence.end(), {2, 3});
  const Eigen::MatrixXi counts = counts_of(sequence, 4);
  const TransitionCommunities c = transition_communities(counts);
  EXPECT_EQ(c.community_of, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(c.community_count, 2);
  // W = C + Cᵀ: 2 x 19 inside each pair, 2 x 1 across; ΣW = 78. Each community holds 38 + 1
  // of the degree: Q = 2 (38 / 78 - (39 / 78)²) = 0.474...
  EXPECT_NEAR(c.modularity, 2 * (38.0 / 78 - (39.0 / 78) * (39.0 / 78)), 1e-12);
}

TEST(TransitionCommunities, RingOfFourCliquesIsFourCommunities) {
  // Four groups of three primitives, each group's members performed in every order many
  // times, consecutive groups linked by one transition (in a ring).
  std::vector<int> sequence;
  for (int g = 0; g < 4; ++g) {
    for (int r = 0; r < 5; ++r) sequence.insert(sequence.end(), {3 * g, 3 * g + 1, 3 * g + 2, 3 * g + 1, 3 * g});
  }
  sequence.push_back(0);  // closes the ring: the last group's 9 to 0
  const TransitionCommunities c = transition_communities(counts_of(sequence, 12));
  EXPECT_EQ(c.community_of, (std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3}));
  EXPECT_GT(c.modularity, 0.6);
}

TEST(TransitionCommunities, WithoutTransitionsEveryPrimitiveIsItsOwn) {
  const TransitionCommunities c = transition_communities(Eigen::MatrixXi::Zero(3, 3));
  EXPECT_EQ(c.community_of, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(c.community_count, 3);
  EXPECT_EQ(c.modularity, 0.0);
  // A primitive that is never followed nor preceded stays alone beside the others.
  Eigen::MatrixXi counts = Eigen::MatrixXi::Zero(3, 3);
  counts(0, 2) = 4;
  counts(2, 0) = 4;
  EXPECT_EQ(transition_communities(counts).community_of, (std::vector<int>{0, 1, 0}));
}

TEST(TransitionCommunities, BadCountsAreRejected) {
  EXPECT_THROW(transition_communities(Eigen::MatrixXi::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXi counts = Eigen::MatrixXi::Zero(2, 2);
  counts(0, 1) = -1;
  EXPECT_THROW(transition_communities(counts), std::invalid_argument);
}

// When behaviors are unions of primitives, the transition graph's modularity is the
// segments' sequence modularity; and the communities found score at least every coarser
// or finer partition tried here (all in one, one per primitive, random unions).
TEST(TransitionCommunities, ModularityIsTheSegmentsSequenceModularity) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int primitives = 3 + trial % 6;
    std::vector<int> sequence, stream_of;
    std::uniform_int_distribution<int> pick(0, primitives - 1), length(5, 40);
    for (int stream = 0; stream < 3; ++stream) {
      const int n = length(rng);
      int current = pick(rng);
      for (int i = 0; i < n; ++i) {
        // Mostly the "next" primitive of a pair, sometimes anything: some structure to find.
        current = std::uniform_real_distribution<double>(0, 1)(rng) < 0.7 ? (current ^ 1) % primitives : pick(rng);
        sequence.push_back(current);
        stream_of.push_back(stream);
      }
    }
    const Eigen::MatrixXi counts = transition_counts(sequence, stream_of, primitives);
    const TransitionCommunities c = transition_communities(counts);
    std::vector<int> behavior_of;
    for (const int p : sequence) behavior_of.push_back(c.community_of[static_cast<size_t>(p)]);
    EXPECT_NEAR(c.modularity, sequence_modularity(behavior_of, stream_of), 1e-12) << trial;
    std::vector<int> one(static_cast<size_t>(primitives), 0), each(static_cast<size_t>(primitives));
    for (int p = 0; p < primitives; ++p) each[static_cast<size_t>(p)] = p;
    EXPECT_GE(c.modularity + 1e-12, transition_modularity(counts, one)) << trial;
    EXPECT_GE(c.modularity + 1e-12, transition_modularity(counts, each)) << trial;
    for (int draw = 0; draw < 10; ++draw) {
      std::vector<int> random(static_cast<size_t>(primitives));
      for (int& x : random) x = std::uniform_int_distribution<int>(0, 2)(rng);
      EXPECT_GE(c.modularity + 1e-12, transition_modularity(counts, random)) << trial << " draw " << draw;
    }
  }
}

}  // namespace
}  // namespace mv
