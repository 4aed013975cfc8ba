#include "engine/manifold/internal/projected_search.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <cfloat>

#include "engine/manifold/internal/pair_kernels.hpp"

namespace mv::internal {

namespace {

constexpr float kExcluded = std::numeric_limits<float>::infinity();

/// Per-thread buffers of the row search.
struct RowSearch {
  std::vector<float> spread;  // s̃(i, ·)
  std::vector<float> sample;
  std::vector<Eigen::Index> nearest;  // step 2's points, increasing index
  std::vector<double> nearest_squared;
  std::vector<double> kth;
  std::vector<Eigen::Index> admitted;  // step 3's points, increasing index
};

double squared(const Eigen::Ref<const PointMatrix>& points, Eigen::Index i, Eigen::Index j) {
  return squared_distance(points.row(i).data(), points.row(j).data(), points.cols());
}

/// The `wanted` points of smallest s̃ (fewer if fewer are not excluded), in index order.
void nearest_projections(Eigen::Index n, size_t wanted, RowSearch& s) {
  // A threshold at least `wanted` points pass, from a strided sample of the row: the scan
  // below then keeps a few dozen points instead of sorting the row.
  const Eigen::Index step = std::max<Eigen::Index>(1, n / 256);
  s.sample.clear();
  for (Eigen::Index j = 0; j < n; j += step) {
    const float value = s.spread[static_cast<size_t>(j)];
    if (value != kExcluded) s.sample.push_back(value);
  }
  float threshold = FLT_MAX;
  if (s.sample.size() >= wanted) {
    std::nth_element(s.sample.begin(), s.sample.begin() + static_cast<std::ptrdiff_t>(wanted - 1), s.sample.end());
    threshold = s.sample[wanted - 1];
  }
  s.nearest.clear();
  append_at_most(s.spread.data(), n, threshold, s.nearest);
  if (s.nearest.size() > wanted) {
    const auto closer = [&](Eigen::Index a, Eigen::Index b) {
      const float sa = s.spread[static_cast<size_t>(a)], sb = s.spread[static_cast<size_t>(b)];
      return sa < sb || (sa == sb && a < b);
    };
    std::nth_element(s.nearest.begin(), s.nearest.begin() + static_cast<std::ptrdiff_t>(wanted - 1), s.nearest.end(),
                     closer);
    s.nearest.resize(wanted);
    std::sort(s.nearest.begin(), s.nearest.end());
  }
}

/// Step 2: the k-th smallest exact squared distance over the nearest projections, an upper
/// bound on the k-th neighbour's.
double kth_neighbor_limit(const Eigen::Ref<const PointMatrix>& points, Eigen::Index i, size_t k, RowSearch& s) {
  nearest_projections(points.rows(), k, s);
  s.nearest_squared.clear();
  for (const Eigen::Index j : s.nearest) s.nearest_squared.push_back(squared(points, i, j));
  // The caller checked that every point has at least k admissible points.
  s.kth = s.nearest_squared;
  std::nth_element(s.kth.begin(), s.kth.begin() + static_cast<std::ptrdiff_t>(k - 1), s.kth.end());
  return s.kth[k - 1];
}

}  // namespace

bool projected_candidates(const Eigen::Ref<const PointMatrix>& points, const ProjectionBounds& bounds,
                          const ProjectedSearchRequest& request, std::vector<std::vector<Candidate>>& candidates) {
  const Eigen::Index n = points.rows();
  candidates.assign(static_cast<size_t>(n), {});
  const double budget = static_cast<double>(n) * static_cast<double>(n) / 16.0;
  std::atomic<double> admitted_total{0};
  std::atomic<bool> gave_up{false};
  const std::vector<Eigen::Index> order = bounds.locality_order();
  mv::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
    RowSearch s;
    s.spread.resize(static_cast<size_t>(bounds.width()));
    for (size_t at = r.begin(); at != r.end(); ++at) {
      const Eigen::Index i = order[at];
      if (gave_up.load(std::memory_order_relaxed)) return;
      bounds.projected_row(i, s.spread.data());
      const auto [begin, end] = request.excluded(i);
      std::fill(s.spread.begin() + begin, s.spread.begin() + end, kExcluded);
      s.nearest.clear();
      const double limit = request.k > 0 ? kth_neighbor_limit(points, i, request.k, s) : request.limit;
      s.admitted.clear();
      append_at_most(s.spread.data(), n, bounds.admit_threshold(i, limit), s.admitted);
      // Past the budget the sum over all rows is past it too: the same answer in any
      // order of rows.
      const double so_far =
          admitted_total.fetch_add(static_cast<double>(s.admitted.size())) + static_cast<double>(s.admitted.size());
      if (so_far > budget) {
        gave_up.store(true, std::memory_order_relaxed);
        return;
      }
      // Exact distances, reusing step 2's (both lists in increasing index order).
      std::vector<Candidate>& out = candidates[static_cast<size_t>(i)];
      size_t known = 0;
      for (const Eigen::Index j : s.admitted) {
        while (known < s.nearest.size() && s.nearest[known] < j) ++known;
        const double d2 =
            known < s.nearest.size() && s.nearest[known] == j ? s.nearest_squared[known] : squared(points, i, j);
        // k-nearest: at least k points are within the limit, so a farther one is out.
        // Epsilon: the caller compares the distance itself with ε.
        if (request.k == 0 || d2 <= limit) out.push_back({d2, d2, j, d2});
      }
    }
  });
  return !gave_up.load();
}

}  // namespace mv::internal
