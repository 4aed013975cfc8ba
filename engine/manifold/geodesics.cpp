#include "engine/manifold/geodesics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mv {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The graph in the compact form the inner loop reads: 32-bit columns next to weights.
struct CompactGraph {
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<double> weights;

  explicit CompactGraph(const NeighborhoodGraph& graph) {
    if (graph.vertex_count() >= (Eigen::Index{1} << 31) ||
        graph.columns.size() >= (size_t{1} << 31)) {
      throw std::invalid_argument("geodesic_distances: graph too large for 32-bit indices");
    }
    offsets.assign(graph.row_offsets.begin(), graph.row_offsets.end());
    columns.assign(graph.columns.begin(), graph.columns.end());
    weights = graph.weights;
  }
  std::uint32_t size() const { return static_cast<std::uint32_t>(offsets.size() - 1); }
};

/// Dijkstra workspace: tentative distances (double) and a binary min-heap of packed 64-bit
/// entries, (distance rounded down to float) << 32 | vertex, with lazy deletion.
///
/// Why packed keys: one integer comparison per heap step and 8-byte entries made this ~1.8×
/// faster than an indexed 4-ary heap with decrease-key on kNN graphs (N = 2000–4000, measured
/// on the benchmark machine). Correctness does not depend on the rounding: an entry is
/// stale when the vertex's current distance rounds to a smaller key, and a vertex whose
/// distance improves after it was expanded is pushed and expanded again (label correcting).
/// Both Dijkstra and this scheme reach the least fixed point of
/// d(v) = min_u fl(d(u) + w(u, v)), so the distances are the same doubles as a textbook
/// Dijkstra's. Pops take the hole to the bottom choosing the smaller child without a
/// data-dependent exit, then sift the last entry up (fewer mispredicted branches).
class Dijkstra {
 public:
  explicit Dijkstra(std::uint32_t n) : distance_(n, kInfinity) { heap_.reserve(n); }

  void run(const CompactGraph& graph, std::uint32_t source, float* out) {
    const std::uint32_t n = graph.size();
    std::fill(distance_.begin(), distance_.end(), kInfinity);
    heap_.clear();
    distance_[source] = 0.0;
    push(key(0.0, source));
    while (!heap_.empty()) {
      const std::uint64_t top = pop();
      const std::uint32_t u = static_cast<std::uint32_t>(top);
      const double du = distance_[u];
      if ((top >> 32) > (key(du, u) >> 32)) continue;  // stale: u has improved since
      for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
        const std::uint32_t v = graph.columns[e];
        const double candidate = du + graph.weights[e];
        if (candidate < distance_[v]) {
          distance_[v] = candidate;
          push(key(candidate, v));
        }
      }
    }
    for (std::uint32_t v = 0; v < n; ++v) out[v] = static_cast<float>(distance_[v]);
  }

 private:
  /// Heap key: the distance rounded down to float (bits of a non-negative float order like
  /// the floats), then the vertex.
  static std::uint64_t key(double distance, std::uint32_t vertex) {
    float rounded = static_cast<float>(distance);
    if (static_cast<double>(rounded) > distance) rounded = std::nextafter(rounded, 0.0f);
    std::uint32_t bits;
    std::memcpy(&bits, &rounded, sizeof bits);
    return (static_cast<std::uint64_t>(bits) << 32) | vertex;
  }
  void sift_up(size_t at, std::uint64_t entry) {
    while (at > 0) {
      const size_t parent = (at - 1) / 2;
      if (!(entry < heap_[parent])) break;
      heap_[at] = heap_[parent];
      at = parent;
    }
    heap_[at] = entry;
  }
  void push(std::uint64_t entry) {
    heap_.push_back(entry);
    sift_up(heap_.size() - 1, entry);
  }
  std::uint64_t pop() {
    const std::uint64_t top = heap_[0];
    const std::uint64_t last = heap_.back();
    heap_.pop_back();
    const size_t size = heap_.size();
    if (size == 0) return top;
    size_t hole = 0;
    while (true) {
      const size_t child = 2 * hole + 1;
      if (child + 1 >= size) {
        if (child < size) {
          heap_[hole] = heap_[child];
          hole = child;
        }
        break;
      }
      const size_t smaller = child + static_cast<size_t>(heap_[child + 1] < heap_[child]);
      heap_[hole] = heap_[smaller];
      hole = smaller;
    }
    sift_up(hole, last);
    return top;
  }

  std::vector<double> distance_;
  std::vector<std::uint64_t> heap_;
};

std::string component_message(const Components& components) {
  std::vector<Eigen::Index> sizes = components.sizes;
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  std::string list;
  const size_t shown = std::min<size_t>(sizes.size(), 10);
  for (size_t c = 0; c < shown; ++c) list += (c ? ", " : "") + std::to_string(sizes[c]);
  if (shown < sizes.size()) list += ", ... (" + std::to_string(sizes.size() - shown) + " more)";
  return "the neighbourhood graph has " + std::to_string(components.count()) +
         " connected components (sizes " + list +
         "); geodesic distances between them are infinite. Raise k (or epsilon), or join the "
         "components by their shortest links (join_components)";
}

}  // namespace

std::string GeodesicOptions::Validate() const {
  if (source_block < 1) {
    return "source_block = " + std::to_string(source_block) + "; violated: source_block >= 1";
  }
  return "";
}

std::string_view to_string(GeodesicStatus status) {
  switch (status) {
    case GeodesicStatus::not_run: return "not_run";
    case GeodesicStatus::ok: return "ok";
    case GeodesicStatus::disconnected_graph: return "disconnected_graph";
  }
  return "unknown";
}

void single_source_distances(const NeighborhoodGraph& graph, Eigen::Index source, float* out) {
  const CompactGraph compact(graph);
  if (source < 0 || source >= graph.vertex_count()) {
    throw std::invalid_argument("single_source_distances: source " + std::to_string(source) +
                                " outside [0, " + std::to_string(graph.vertex_count()) + ")");
  }
  Dijkstra(compact.size()).run(compact, static_cast<std::uint32_t>(source), out);
}

GeodesicResult geodesic_distances(const NeighborhoodGraph& graph, const GeodesicOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("GeodesicOptions: " + why);
  }
  GeodesicResult result;
  result.components = graph_components(graph);
  if (result.components.count() > 1) {
    result.status = GeodesicStatus::disconnected_graph;
    result.message = component_message(result.components);
    return result;
  }
  const CompactGraph compact(graph);
  const Eigen::Index n = graph.vertex_count();
  result.distances.resize(n, n);
  const Eigen::Index block = options.source_block;
  const Eigen::Index blocks = (n + block - 1) / block;
  tbb::parallel_for(Eigen::Index{0}, blocks, [&](Eigen::Index b) {
    Dijkstra dijkstra(compact.size());
    const Eigen::Index end = std::min(n, (b + 1) * block);
    for (Eigen::Index s = b * block; s < end; ++s) {
      dijkstra.run(compact, static_cast<std::uint32_t>(s), result.distances.row(s).data());
    }
  });
  // Exact symmetry, tile by tile (disjoint tiles: no races, any thread count).
  constexpr Eigen::Index kTile = 64;
  const Eigen::Index tiles = (n + kTile - 1) / kTile;
  GeodesicMatrix& d = result.distances;
  tbb::parallel_for(Eigen::Index{0}, tiles, [&](Eigen::Index ti) {
    for (Eigen::Index tj = ti; tj < tiles; ++tj) {
      const Eigen::Index i_end = std::min(n, (ti + 1) * kTile);
      for (Eigen::Index i = ti * kTile; i < i_end; ++i) {
        const Eigen::Index j_begin = tj == ti ? i + 1 : tj * kTile;
        const Eigen::Index j_end = std::min(n, (tj + 1) * kTile);
        for (Eigen::Index j = j_begin; j < j_end; ++j) {
          const float m = std::min(d(i, j), d(j, i));
          d(i, j) = m;
          d(j, i) = m;
        }
      }
    }
  });
  result.status = GeodesicStatus::ok;
  result.message.clear();
  return result;
}

}  // namespace mv
