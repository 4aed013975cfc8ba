// Behaviors from the transition graph (derive.behavior_grouping: transitions) at vocabulary
// sizes from a session's (200 primitives) to a global vocabulary's (4000): P primitives in
// behaviors of 5, each behavior cycling through its primitives 2-6 times, then a jump to a
// random behavior; 10 segments per primitive. Counts are built outside the timed loop.
//
//   build/perf/bench_behaviors [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "engine/vocab/behavior.hpp"
#include "engine/vocab/transition_communities.hpp"

namespace {

Eigen::MatrixXi designed_counts(int primitives, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int behaviors = primitives / 5;
  std::vector<int> sequence;
  while (static_cast<int>(sequence.size()) < 10 * primitives) {
    const int b = static_cast<int>(rng() % static_cast<std::uint64_t>(behaviors));
    const int cycles = 2 + static_cast<int>(rng() % 5);
    for (int c = 0; c < cycles; ++c) {
      for (int k = 0; k < 5; ++k) sequence.push_back(5 * b + k);
    }
  }
  return mv::transition_counts(sequence, std::vector<int>(sequence.size(), 0), primitives);
}

void BM_TransitionCommunities(benchmark::State& state) {
  const Eigen::MatrixXi counts = designed_counts(static_cast<int>(state.range(0)), 1);
  int communities = 0;
  for (auto _ : state) {
    const mv::TransitionCommunities c = mv::transition_communities(counts);
    communities = c.community_count;
    benchmark::DoNotOptimize(c.modularity);
  }
  state.counters["communities"] = communities;
}

}  // namespace

BENCHMARK(BM_TransitionCommunities)
    ->ArgName("primitives")
    ->Arg(200)
    ->Arg(1000)
    ->Arg(4000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
