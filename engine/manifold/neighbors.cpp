#include "engine/manifold/neighbors.hpp"

#include "engine/parallel/parallel_for.hpp"
#include <tbb/spin_mutex.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "engine/manifold/internal/approximate_distances.hpp"
#include "engine/manifold/internal/neighbor_search.hpp"
#include "engine/manifold/internal/projected_search.hpp"
#include "engine/numeric/finite.hpp"
#include "engine/manifold/internal/format.hpp"

namespace mv {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using internal::Candidate;

/// Candidates of one point, gathered from many tiles in any order. `limit` only falls: for
/// k-nearest it is the k-th smallest upper bound seen, an upper bound on the exact k-th
/// squared distance, so a candidate whose lower bound exceeds it can never be a neighbour.
/// The set that survives the final filter is therefore the same for any tile order.
struct RowCandidates {
  tbb::spin_mutex mutex;
  std::vector<Candidate> list;
  std::atomic<double> limit{kInfinity};
};

/// k-th smallest upper bound of `list` (k ≥ 1, list.size() ≥ k). Reorders `scratch`.
double kth_upper(const std::vector<Candidate>& list, size_t k, std::vector<double>& scratch) {
  scratch.clear();
  for (const Candidate& c : list) scratch.push_back(c.upper);
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k - 1), scratch.end());
  return scratch[k - 1];
}

void keep_below(std::vector<Candidate>& list, double limit) {
  std::erase_if(list, [limit](const Candidate& c) { return c.lower > limit; });
}

/// Whether j is excluded from the spatial neighbourhood of i (itself or trivially near).
struct TrivialWindow {
  const SequenceLayout& layout;
  Eigen::Index window;
  bool excludes(Eigen::Index i, Eigen::Index j) const {
    const Eigen::Index gap = i > j ? i - j : j - i;
    return gap <= window && layout.sequence_of(i) == layout.sequence_of(j);
  }
  /// [begin, end) of the points excluded for i, itself included.
  std::pair<Eigen::Index, Eigen::Index> excluded_range(Eigen::Index i) const {
    const Eigen::Index s = layout.sequence_of(i);
    return {std::max(layout.starts()[static_cast<size_t>(s)], i - window),
            std::min(layout.sequence_end(s), i + window + 1)};
  }
  Eigen::Index excluded_count(Eigen::Index i) const {
    const auto [begin, end] = excluded_range(i);
    return end - begin;
  }
};

/// Candidates of every point from float Gram tiles over all pairs.
void collect_tile_candidates(const internal::ApproximateDistances& approximate, const TrivialWindow& trivial, bool knn,
                             size_t k, std::vector<RowCandidates>& rows) {
  // Offers the candidates of row i found in one tile; `gram_of(m)` is the Gram entry of
  // (i, first + m).
  auto offer = [&](Eigen::Index i, Eigen::Index first, Eigen::Index count, auto gram_of, std::vector<Candidate>& local,
                   std::vector<double>& scratch) {
    RowCandidates& row = rows[static_cast<size_t>(i)];
    double limit = row.limit.load(std::memory_order_relaxed);
    local.clear();
    for (Eigen::Index m = 0; m < count; ++m) {
      const Eigen::Index j = first + m;
      if (trivial.excludes(i, j)) continue;
      const double a = approximate.approximate(i, j, gram_of(m));
      const double tau = approximate.bound(i, j);
      if (a - tau <= limit) local.push_back({a - tau, a + tau, j});
    }
    if (knn && local.size() > k) {
      const double local_limit = kth_upper(local, k, scratch);
      if (local_limit < limit) {
        limit = local_limit;
        keep_below(local, limit);
        // Publish at once, so that the next tiles of this point filter early.
        double current = row.limit.load(std::memory_order_relaxed);
        while (limit < current && !row.limit.compare_exchange_weak(current, limit, std::memory_order_relaxed)) {
        }
      }
    }
    if (local.empty()) return;
    const tbb::spin_mutex::scoped_lock lock(row.mutex);
    row.list.insert(row.list.end(), local.begin(), local.end());
    if (knn && row.list.size() > 4 * k + 16) {
      const double merged = kth_upper(row.list, k, scratch);
      keep_below(row.list, merged);
      double current = row.limit.load(std::memory_order_relaxed);
      while (merged < current && !row.limit.compare_exchange_weak(current, merged, std::memory_order_relaxed)) {
      }
    }
  };

  approximate.for_each_tile([&](Eigen::Index row0, Eigen::Index row_count, Eigen::Index col0, Eigen::Index col_count,
                                const internal::ApproximateDistances::FloatMatrix& gram) {
    std::vector<Candidate> local;
    std::vector<double> scratch;
    local.reserve(static_cast<size_t>(col_count));
    for (Eigen::Index a = 0; a < row_count; ++a) {
      offer(
          row0 + a, col0, col_count, [&](Eigen::Index m) { return gram(a, m); }, local, scratch);
    }
    if (col0 != row0) {
      for (Eigen::Index b = 0; b < col_count; ++b) {
        offer(
            col0 + b, row0, row_count, [&](Eigen::Index m) { return gram(m, b); }, local, scratch);
      }
    }
  });
}

bool prefers_projection(Eigen::Index points) {
  // Below this the Gram tiles over all pairs cost little. Above it the projection wins in
  // any dimension: in 3-D its three directions are exact, and the tiles' per-pair work
  // dominates (N = 20 000 swiss roll: 0.7 s against 4.6 s).
  return points >= 256;
}

std::string check_points(const Eigen::Ref<const PointMatrix>& points) {
  // Rows of a Ref may be padded: check row by row.
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const size_t cols = static_cast<size_t>(points.cols());
    if (numeric::first_non_finite(points.row(i).data(), cols) != cols) {
      return "point " + std::to_string(i) + " has a non-finite coordinate";
    }
  }
  return "";
}

}  // namespace

std::string_view to_string(NeighborhoodType type) {
  switch (type) {
    case NeighborhoodType::k_nearest:
      return "k_nearest";
    case NeighborhoodType::epsilon_ball:
      return "epsilon_ball";
  }
  return "unknown";
}

std::optional<NeighborhoodType> neighborhood_type_from_string(std::string_view text) {
  if (text == "k_nearest") return NeighborhoodType::k_nearest;
  if (text == "epsilon_ball") return NeighborhoodType::epsilon_ball;
  return std::nullopt;
}

std::string_view to_string(DistanceMetric metric) {
  switch (metric) {
    case DistanceMetric::euclidean:
      return "euclidean";
    case DistanceMetric::phase_space:
      return "phase_space";
  }
  return "unknown";
}

std::optional<DistanceMetric> distance_metric_from_string(std::string_view text) {
  if (text == "euclidean") return DistanceMetric::euclidean;
  if (text == "phase_space") return DistanceMetric::phase_space;
  return std::nullopt;
}

std::string NeighborhoodOptions::Validate() const {
  if (type == NeighborhoodType::k_nearest && k < 1) {
    return "k = " + std::to_string(k) + "; violated: k >= 1";
  }
  if (type == NeighborhoodType::epsilon_ball && !(epsilon > 0.0 && std::isfinite(epsilon))) {
    return "epsilon = " + internal::format_number(epsilon) + "; violated: 0 < epsilon < inf";
  }
  if (trivial_window < 0) {
    return "trivial_window = " + std::to_string(trivial_window) + "; violated: trivial_window >= 0";
  }
  return "";
}

double point_distance(const Eigen::Ref<const PointMatrix>& points, Eigen::Index i, Eigen::Index j) {
  return internal::exact_distance(points, i, j);
}

Neighborhoods find_neighborhoods(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                                 const NeighborhoodOptions& options) {
  return internal::find_neighborhoods(points, layout, options, internal::CandidateSearch::automatic);
}

namespace internal {

Neighborhoods find_neighborhoods(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                                 const NeighborhoodOptions& options, CandidateSearch search, bool* projected) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("NeighborhoodOptions: " + why);
  }
  const Eigen::Index n = points.rows();
  if (layout.point_count() != n) {
    throw std::invalid_argument("find_neighborhoods: layout has " + std::to_string(layout.point_count()) +
                                " points, expected " + std::to_string(n));
  }
  if (const std::string why = check_points(points); !why.empty()) {
    throw std::invalid_argument("find_neighborhoods: " + why);
  }
  const bool knn = options.type == NeighborhoodType::k_nearest;
  const size_t k = static_cast<size_t>(options.k);
  const TrivialWindow trivial{layout, options.trivial_window};
  if (knn) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index available = n - trivial.excluded_count(i);
      if (available < options.k) {
        throw std::invalid_argument("k = " + std::to_string(options.k) + " but point " + std::to_string(i) +
                                    " has only " + std::to_string(available) + " points outside its trivial window (" +
                                    std::to_string(n) +
                                    " points, trivial_window = " + std::to_string(options.trivial_window) + ")");
      }
    }
  }

  const double fixed_limit = knn ? kInfinity : options.epsilon * options.epsilon;
  std::vector<RowCandidates> rows(static_cast<size_t>(n));
  if (!knn) {
    for (RowCandidates& r : rows) r.limit.store(fixed_limit, std::memory_order_relaxed);
  }
  const bool try_projection =
      search == CandidateSearch::projected || (search == CandidateSearch::automatic && prefers_projection(n));
  bool found = false;
  if (try_projection) {
    const internal::ProjectionBounds bounds(points);
    if (bounds.usable()) {
      internal::ProjectedSearchRequest request;
      request.k = knn ? k : 0;
      request.limit = fixed_limit;
      request.excluded = [&](Eigen::Index i) { return trivial.excluded_range(i); };
      std::vector<std::vector<Candidate>> lists;
      found = internal::projected_candidates(points, bounds, request, lists);
      if (found) {
        for (Eigen::Index i = 0; i < n; ++i) {
          rows[static_cast<size_t>(i)].list = std::move(lists[static_cast<size_t>(i)]);
        }
      }
    }
  }
  if (projected != nullptr) *projected = found;
  if (!found) collect_tile_candidates(internal::ApproximateDistances(points), trivial, knn, k, rows);

  // Exact decision in double on the surviving candidates, per point.
  std::vector<std::vector<std::pair<double, Eigen::Index>>> chosen(static_cast<size_t>(n));
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 16), [&](const tbb::blocked_range<Eigen::Index>& r) {
    std::vector<double> scratch;
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      std::vector<Candidate>& list = rows[static_cast<size_t>(i)].list;
      // Every search keeps at least the k true neighbours; fewer is a bug, not bad input.
      if (knn && list.size() < k) {
        throw std::logic_error("find_neighborhoods: point " + std::to_string(i) + " kept " +
                               std::to_string(list.size()) + " candidates for k = " + std::to_string(k));
      }
      // (Epsilon candidates were kept against ε² already; the exact distance decides.)
      if (knn) keep_below(list, kth_upper(list, k, scratch));
      auto& out = chosen[static_cast<size_t>(i)];
      out.reserve(list.size());
      for (const Candidate& c : list) {
        out.emplace_back(std::isnan(c.exact) ? internal::exact_distance(points, i, c.index) : std::sqrt(c.exact),
                         c.index);
      }
      std::sort(out.begin(), out.end());
      if (knn) {
        out.resize(k);
      } else {
        std::erase_if(out, [&](const auto& e) { return e.first > options.epsilon; });
      }
      std::vector<Candidate>().swap(list);
    }
  });

  Neighborhoods result;
  result.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    result.offsets[static_cast<size_t>(i) + 1] =
        result.offsets[static_cast<size_t>(i)] + static_cast<Eigen::Index>(chosen[static_cast<size_t>(i)].size());
  }
  result.indices.reserve(static_cast<size_t>(result.offsets.back()));
  result.distances.reserve(static_cast<size_t>(result.offsets.back()));
  for (const auto& out : chosen) {
    for (const auto& [distance, index] : out) {
      result.indices.push_back(index);
      result.distances.push_back(distance);
    }
  }
  return result;
}

}  // namespace internal

PointMatrix phase_space_points(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                               double velocity_weight) {
  const Eigen::Index n = points.rows();
  const Eigen::Index dims = points.cols();
  if (layout.point_count() != n) {
    throw std::invalid_argument("phase_space_points: layout has " + std::to_string(layout.point_count()) +
                                " points, expected " + std::to_string(n));
  }
  PointMatrix out(n, 2 * dims);
  out.leftCols(dims) = points;
  for (Eigen::Index s = 0; s < layout.sequence_count(); ++s) {
    const Eigen::Index begin = layout.starts()[static_cast<size_t>(s)];
    const Eigen::Index end = layout.sequence_end(s);
    for (Eigen::Index i = begin; i < end; ++i) {
      if (end - begin == 1) {
        out.row(i).rightCols(dims).setZero();
      } else if (i == begin) {
        out.row(i).rightCols(dims) = velocity_weight * (points.row(i + 1) - points.row(i));
      } else if (i == end - 1) {
        out.row(i).rightCols(dims) = velocity_weight * (points.row(i) - points.row(i - 1));
      } else {
        out.row(i).rightCols(dims) = (0.5 * velocity_weight) * (points.row(i + 1) - points.row(i - 1));
      }
    }
  }
  return out;
}

std::vector<PointLink> shortest_component_links(const Eigen::Ref<const PointMatrix>& points,
                                                const std::vector<Eigen::Index>& component_of,
                                                Eigen::Index component_count) {
  const Eigen::Index n = points.rows();
  if (static_cast<Eigen::Index>(component_of.size()) != n) {
    throw std::invalid_argument("shortest_component_links: " + std::to_string(component_of.size()) +
                                " component labels, expected " + std::to_string(n));
  }
  if (component_count < 2) return {};
  const size_t c = static_cast<size_t>(component_count);
  const internal::ApproximateDistances approximate(points);
  auto pair_slot = [&](Eigen::Index i, Eigen::Index j) {
    const size_t a = static_cast<size_t>(component_of[static_cast<size_t>(i)]);
    const size_t b = static_cast<size_t>(component_of[static_cast<size_t>(j)]);
    return std::min(a, b) * c + std::max(a, b);
  };
  // Pass 1: the smallest upper bound per component pair (a min: order-independent).
  std::unique_ptr<std::atomic<double>[]> best(new std::atomic<double>[c * c]);
  for (size_t s = 0; s < c * c; ++s) best[s].store(kInfinity, std::memory_order_relaxed);
  approximate.for_each_tile([&](Eigen::Index row0, Eigen::Index rows, Eigen::Index col0, Eigen::Index cols,
                                const internal::ApproximateDistances::FloatMatrix& gram) {
    for (Eigen::Index a = 0; a < rows; ++a) {
      for (Eigen::Index b = 0; b < cols; ++b) {
        const Eigen::Index i = row0 + a, j = col0 + b;
        if (component_of[static_cast<size_t>(i)] == component_of[static_cast<size_t>(j)]) {
          continue;
        }
        const double upper = approximate.approximate(i, j, gram(a, b)) + approximate.bound(i, j);
        std::atomic<double>& slot = best[pair_slot(i, j)];
        double current = slot.load(std::memory_order_relaxed);
        while (upper < current && !slot.compare_exchange_weak(current, upper)) {
        }
      }
    }
  });
  // Pass 2: every pair whose lower bound reaches that minimum, decided exactly.
  tbb::spin_mutex mutex;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> candidates;
  approximate.for_each_tile([&](Eigen::Index row0, Eigen::Index rows, Eigen::Index col0, Eigen::Index cols,
                                const internal::ApproximateDistances::FloatMatrix& gram) {
    std::vector<std::pair<Eigen::Index, Eigen::Index>> local;
    for (Eigen::Index a = 0; a < rows; ++a) {
      for (Eigen::Index b = 0; b < cols; ++b) {
        const Eigen::Index i = row0 + a, j = col0 + b;
        if (component_of[static_cast<size_t>(i)] == component_of[static_cast<size_t>(j)]) {
          continue;
        }
        const double lower = approximate.approximate(i, j, gram(a, b)) - approximate.bound(i, j);
        if (lower <= best[pair_slot(i, j)].load(std::memory_order_relaxed)) {
          local.emplace_back(std::min(i, j), std::max(i, j));
        }
      }
    }
    const tbb::spin_mutex::scoped_lock lock(mutex);
    candidates.insert(candidates.end(), local.begin(), local.end());
  });
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  // (component pair, distance, a, b): the first entry per component pair wins.
  std::vector<std::tuple<size_t, double, Eigen::Index, Eigen::Index>> exact(candidates.size());
  mv::parallel_for(size_t{0}, candidates.size(), [&](size_t m) {
    const auto [i, j] = candidates[m];
    exact[m] = {pair_slot(i, j), internal::exact_distance(points, i, j), i, j};
  });
  std::sort(exact.begin(), exact.end());
  std::vector<PointLink> links;
  for (size_t m = 0; m < exact.size(); ++m) {
    if (m > 0 && std::get<0>(exact[m]) == std::get<0>(exact[m - 1])) continue;
    links.push_back({std::get<2>(exact[m]), std::get<3>(exact[m]), std::get<1>(exact[m])});
  }
  return links;
}

}  // namespace mv
