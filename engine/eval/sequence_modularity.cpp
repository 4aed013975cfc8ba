#include "engine/eval/sequence_modularity.hpp"

#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "engine/eval/clustering_metrics.hpp"

namespace mv {

double sequence_modularity(std::span<const int> label, std::span<const int> stream_of) {
  if (label.size() != stream_of.size()) throw std::invalid_argument("sequence_modularity: sizes differ");
  double links = 0;
  double inside = 0;
  std::map<int, double> degree;  // link ends per cluster
  for (size_t i = 0; i + 1 < label.size(); ++i) {
    if (stream_of[i] != stream_of[i + 1]) continue;
    links += 1;
    inside += label[i] == label[i + 1];
    degree[label[i]] += 1;
    degree[label[i + 1]] += 1;
  }
  if (links == 0) return 0;
  double expected = 0;
  for (const auto& [cluster, ends] : degree) expected += (ends / (2 * links)) * (ends / (2 * links));
  return inside / links - expected;
}

double successor_agreement(std::span<const int> label, std::span<const int> stream_of) {
  if (label.size() != stream_of.size()) throw std::invalid_argument("successor_agreement: sizes differ");
  std::vector<int> now, next;
  for (size_t i = 0; i + 1 < label.size(); ++i) {
    if (stream_of[i] != stream_of[i + 1]) continue;
    now.push_back(label[i]);
    next.push_back(label[i + 1]);
  }
  const bool singletons = std::set<int>(label.begin(), label.end()).size() == label.size();
  if (now.empty() || singletons) return 0.0;
  return adjusted_rand_index(contingency_table(now, next));
}

}  // namespace mv
