#include "engine/manifold/geodesics.hpp"

#include <tbb/enumerable_thread_specific.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/numeric/huge_pages.hpp"

namespace mv {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The graph in the compact form the inner loop reads: 32-bit columns next to weights.
struct CompactGraph {
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<double> weights;

  explicit CompactGraph(const NeighborhoodGraph& graph) {
    if (graph.vertex_count() >= (Eigen::Index{1} << 31) || graph.columns.size() >= (size_t{1} << 31)) {
      throw std::invalid_argument("geodesic_distances: graph too large for 32-bit indices");
    }
    offsets.assign(graph.row_offsets.begin(), graph.row_offsets.end());
    columns.assign(graph.columns.begin(), graph.columns.end());
    weights = graph.weights;
  }
  std::uint32_t size() const { return static_cast<std::uint32_t>(offsets.size() - 1); }
};

/// An edge from a vertex whose distances are known to one whose distances are not.
struct BoundaryEdge {
  std::uint32_t from;
  std::uint32_t to;
  double weight;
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

  /// Distances from `source` to the vertices [known, n), given row[u] = D(source, u) for
  /// every u < known (from earlier sources, by symmetry). A shortest path to an unknown
  /// vertex either stays among unknown vertices or leaves the known set for the last time
  /// over a boundary edge (u known, v unknown), so seeding v with row[u] + w(u, v) and
  /// running Dijkstra on the unknown vertices alone is exact, with about half the work.
  /// The seeds are radix-sorted into a second queue that is merged with the heap, so the
  /// heap holds only the entries that improve on a seed (2× faster than pushing the seeds).
  void run_from_known(const CompactGraph& graph, std::uint32_t source, std::uint32_t known,
                      std::span<const BoundaryEdge> boundary, float* row) {
    const std::uint32_t n = graph.size();
    std::fill(distance_.begin() + known, distance_.end(), kInfinity);
    for (const BoundaryEdge& e : boundary) {
      const double candidate = static_cast<double>(row[e.from]) + e.weight;
      if (candidate < distance_[e.to]) distance_[e.to] = candidate;
    }
    distance_[source] = 0.0;
    seeds_.clear();
    for (std::uint32_t v = known; v < n; ++v) {
      if (distance_[v] < kInfinity) seeds_.push_back(key(distance_[v], v));
    }
    sort_by_distance(seeds_);
    heap_.clear();
    size_t next_seed = 0;
    while (true) {
      std::uint64_t top;
      if (next_seed < seeds_.size() && (heap_.empty() || seeds_[next_seed] < heap_[0])) {
        top = seeds_[next_seed++];
      } else if (!heap_.empty()) {
        top = pop();
      } else {
        break;
      }
      const std::uint32_t u = static_cast<std::uint32_t>(top);
      const double du = distance_[u];
      if ((top >> 32) > (key(du, u) >> 32)) continue;  // stale: u has improved since
      // Columns are sorted: the unknown neighbours are the tail of the row.
      for (std::uint32_t e = graph.offsets[u + 1]; e > graph.offsets[u];) {
        --e;
        const std::uint32_t v = graph.columns[e];
        if (v < known) break;
        const double candidate = du + graph.weights[e];
        if (candidate < distance_[v]) {
          distance_[v] = candidate;
          push(key(candidate, v));
        }
      }
    }
    for (std::uint32_t v = known; v < n; ++v) row[v] = static_cast<float>(distance_[v]);
  }

 private:
  /// Stable LSD radix sort on the distance half of the keys (three 11-bit digits); entries
  /// of equal distance stay in vertex order.
  void sort_by_distance(std::vector<std::uint64_t>& keys) {
    scratch_.resize(keys.size());
    for (int digit = 0; digit < 3; ++digit) {
      const int shift = 32 + 11 * digit;
      std::uint32_t count[2049] = {};
      for (const std::uint64_t k : keys) ++count[((k >> shift) & 2047) + 1];
      for (int b = 0; b < 2048; ++b) count[b + 1] += count[b];
      for (const std::uint64_t k : keys) scratch_[count[(k >> shift) & 2047]++] = k;
      keys.swap(scratch_);
    }
  }

  /// Heap key: the distance rounded down to float (bits of a non-negative float order like
  /// the floats), then the vertex.
  static std::uint64_t key(double distance, std::uint32_t vertex) {
    const float rounded = static_cast<float>(distance);
    std::uint32_t bits;
    std::memcpy(&bits, &rounded, sizeof bits);
    // Rounded up: step to the next smaller float (bits − 1 for a positive float).
    if (static_cast<double>(rounded) > distance) --bits;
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
  std::vector<std::uint64_t> seeds_;
  std::vector<std::uint64_t> scratch_;
};

std::string component_message(const Components& components) {
  std::vector<Eigen::Index> sizes = components.sizes;
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  std::string list;
  const size_t shown = std::min<size_t>(sizes.size(), 10);
  for (size_t c = 0; c < shown; ++c) list += (c ? ", " : "") + std::to_string(sizes[c]);
  if (shown < sizes.size()) list += ", ... (" + std::to_string(sizes.size() - shown) + " more)";
  return "the neighbourhood graph has " + std::to_string(components.count()) + " connected components (sizes " + list +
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
    case GeodesicStatus::not_run:
      return "not_run";
    case GeodesicStatus::ok:
      return "ok";
    case GeodesicStatus::disconnected_graph:
      return "disconnected_graph";
  }
  return "unknown";
}

struct SingleSourcePaths::State {
  explicit State(const NeighborhoodGraph& graph)
      : compact(graph), workspaces([this] { return Dijkstra(compact.size()); }) {}
  CompactGraph compact;
  tbb::enumerable_thread_specific<Dijkstra> workspaces;
};

SingleSourcePaths::SingleSourcePaths(const NeighborhoodGraph& graph) : state_(std::make_unique<State>(graph)) {}

SingleSourcePaths::~SingleSourcePaths() = default;

void SingleSourcePaths::run(Eigen::Index source, float* out) const {
  if (source < 0 || source >= static_cast<Eigen::Index>(state_->compact.size())) {
    throw std::invalid_argument("single-source shortest paths: source " + std::to_string(source) + " outside [0, " +
                                std::to_string(state_->compact.size()) + ")");
  }
  state_->workspaces.local().run(state_->compact, static_cast<std::uint32_t>(source), out);
}

void single_source_distances(const NeighborhoodGraph& graph, Eigen::Index source, float* out) {
  SingleSourcePaths(graph).run(source, out);
}

GeodesicMatrix geodesic_rows(const NeighborhoodGraph& graph, const std::vector<Eigen::Index>& sources) {
  const CompactGraph compact(graph);
  const Eigen::Index n = graph.vertex_count();
  for (const Eigen::Index s : sources) {
    if (s < 0 || s >= n) {
      throw std::invalid_argument("geodesic_rows: source " + std::to_string(s) + " outside [0, " + std::to_string(n) +
                                  ")");
    }
  }
  GeodesicMatrix rows(static_cast<Eigen::Index>(sources.size()), n);
  tbb::enumerable_thread_specific<Dijkstra> workspaces([&] { return Dijkstra(compact.size()); });
  mv::parallel_for(size_t{0}, sources.size(), [&](size_t r) {
    workspaces.local().run(compact, static_cast<std::uint32_t>(sources[r]),
                           rows.row(static_cast<Eigen::Index>(r)).data());
  });
  return rows;
}

Eigen::VectorXd mean_squared_geodesics(const NeighborhoodGraph& graph) {
  if (const Components components = graph_components(graph); components.count() > 1) {
    throw std::invalid_argument("mean_squared_geodesics: " + component_message(components));
  }
  const CompactGraph compact(graph);
  const Eigen::Index n = graph.vertex_count();
  Eigen::VectorXd mean(n);
  struct Workspace {
    Dijkstra dijkstra;
    std::vector<float> row;
  };
  tbb::enumerable_thread_specific<Workspace> workspaces([&] {
    return Workspace{Dijkstra(compact.size()), std::vector<float>(static_cast<size_t>(n))};
  });
  mv::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index s) {
    Workspace& w = workspaces.local();
    w.dijkstra.run(compact, static_cast<std::uint32_t>(s), w.row.data());
    double sum = 0;
    for (const float d : w.row) sum += static_cast<double>(d) * static_cast<double>(d);
    mean[s] = sum / static_cast<double>(n);
  });
  return mean;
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
  numeric::advise_huge_pages(result.distances.data(), sizeof(float) * static_cast<size_t>(n * n));
  GeodesicMatrix& d = result.distances;
  // Sources run in waves of `source_block`, in parallel inside a wave. Before a wave, the
  // rows of all earlier sources are complete, so by symmetry the new rows already know
  // their distances to those vertices (copied, a transpose), and each source only searches
  // the rest (Dijkstra::run_from_known). The waves are fixed by the option, not by the
  // thread count: the result is the same for any number of threads.
  const Eigen::Index wave = options.source_block;
  tbb::enumerable_thread_specific<Dijkstra> workspaces([&] { return Dijkstra(compact.size()); });
  std::vector<BoundaryEdge> boundary;
  for (Eigen::Index begin = 0; begin < n; begin += wave) {
    const Eigen::Index end = std::min(n, begin + wave);
    const std::uint32_t known = static_cast<std::uint32_t>(begin);
    // Copy D(u, s) into row s for every known u (blocks of known rows in parallel).
    constexpr Eigen::Index kChunk = 256;
    mv::parallel_for(Eigen::Index{0}, (begin + kChunk - 1) / kChunk, [&](Eigen::Index c) {
      const Eigen::Index u_end = std::min(begin, (c + 1) * kChunk);
      for (Eigen::Index s = begin; s < end; ++s) {
        for (Eigen::Index u = c * kChunk; u < u_end; ++u) d(s, u) = d(u, s);
      }
    });
    boundary.clear();
    for (std::uint32_t u = 0; u < known; ++u) {
      for (std::uint32_t e = compact.offsets[u + 1]; e > compact.offsets[u];) {
        --e;
        if (compact.columns[e] < known) break;
        boundary.push_back({u, compact.columns[e], compact.weights[e]});
      }
    }
    mv::parallel_for(begin, end, [&](Eigen::Index s) {
      workspaces.local().run_from_known(compact, static_cast<std::uint32_t>(s), known, boundary, d.row(s).data());
    });
    // Inside a wave both directions were searched; they can differ in the last bit (a path
    // summed from either end): keep the smaller, for exact symmetry.
    for (Eigen::Index i = begin; i < end; ++i) {
      for (Eigen::Index j = i + 1; j < end; ++j) {
        const float m = std::min(d(i, j), d(j, i));
        d(i, j) = m;
        d(j, i) = m;
      }
    }
  }
  result.status = GeodesicStatus::ok;
  result.message.clear();
  return result;
}

}  // namespace mv
