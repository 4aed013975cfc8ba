#include "engine/eval/clustering_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mv {

namespace {

using Counts = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;

std::vector<int> distinct_sorted(std::span<const int> labels) {
  std::vector<int> values(labels.begin(), labels.end());
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

int index_of(const std::vector<int>& sorted, int value) {
  return static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), value) - sorted.begin());
}

double entropy(const Counts& sizes, double n) {
  double h = 0.0;
  for (Eigen::Index i = 0; i < sizes.size(); ++i) {
    const double p = static_cast<double>(sizes(i)) / n;
    h -= p * (std::log(static_cast<double>(sizes(i))) - std::log(n));
  }
  return h;
}

// log k! for k = 0 .. n. lgamma_r, not std::lgamma: glibc's lgamma writes the global
// signgam, a data race when tune scores settings in parallel (found by ThreadSanitizer).
std::vector<double> log_factorials(std::int64_t n) {
  std::vector<double> table(static_cast<std::size_t>(n + 1));
  int sign = 0;
  for (std::int64_t k = 0; k <= n; ++k) table[k] = lgamma_r(static_cast<double>(k) + 1.0, &sign);
  return table;
}

// Probabilities below this are dropped: at most ~1e8 of them enter any sum, far below the
// 1e-17 resolution asked of E[max].
constexpr double kNegligibleTerm = 1e-30;

// The class counts of one cluster of `draws` items, drawn without replacement from a
// population with class sizes `sizes`, and E[max of the counts].
class ClusterDraw {
 public:
  ClusterDraw(const std::vector<std::int64_t>& sizes, std::int64_t draws, const std::vector<double>& log_factorial)
      : sizes_(sizes), draws_(draws), log_factorial_(log_factorial) {
    for (std::int64_t a : sizes_) population_ += a;
  }

  // E[max] = sum_{s >= 0} P(max > s).
  double expected_max() {
    constexpr double kNegligibleSum = 1e-17;
    const std::int64_t m = draws_;
    if (m == 0) return 0.0;
    std::int64_t top = 0;  // P(max <= s) = 1 for s >= top
    for (std::int64_t a : sizes_) top = std::max(top, std::min(a, m));
    // Bounds from the marginal laws: P(max <= s) <= min_i P(n_i <= s) and
    // P(max > s) <= sum_i P(n_i > s). Outside [begin, end) the terms are within 1e-17 of 1
    // (below) or of 0 (above), so only the window is computed exactly.
    std::vector<double> low_bound(static_cast<std::size_t>(top), 1.0);
    std::vector<double> high_bound(static_cast<std::size_t>(top), 0.0);
    for (std::int64_t a : sizes_) {
      std::vector<double> pmf(static_cast<std::size_t>(m + 1), 0.0);
      law(population_, a, m, m);
      for (std::size_t t = 0; t < terms_.size(); ++t) pmf[first_ + t] = terms_[t];
      double cdf = 0.0;
      for (std::int64_t s = 0; s < top; ++s) {
        cdf += pmf[s];
        low_bound[s] = std::min(low_bound[s], cdf);
      }
      double tail = 0.0;
      for (std::int64_t s = m - 1; s >= 0; --s) {
        tail += pmf[s + 1];
        if (s < top) high_bound[s] += tail;
      }
    }
    std::int64_t begin = 0;
    while (begin < top && low_bound[begin] <= kNegligibleSum) ++begin;
    std::int64_t end = top;
    while (end > begin && high_bound[end - 1] < kNegligibleSum) --end;

    double expectation = static_cast<double>(begin);
    for (std::int64_t s = begin; s < end; ++s) expectation += 1.0 - all_at_most(s);
    return expectation;
  }

 private:
  double log_choose(std::int64_t n, std::int64_t k) const {
    return log_factorial_[n] - log_factorial_[k] - log_factorial_[n - k];
  }

  // Hypergeometric law of k, the items of a class of `size` (of `population`) among `draws`,
  // for k <= cap: the terms above kNegligibleTerm into terms_ (k = first_ + index). The law is
  // unimodal, so they are found by walking out from the mode with the ratio of successive
  // terms: O(standard deviation) work and one exp per call.
  void law(std::int64_t population, std::int64_t size, std::int64_t draws, std::int64_t cap) {
    terms_.clear();
    below_.clear();
    const std::int64_t lowest = std::max<std::int64_t>(0, draws - (population - size));
    const std::int64_t highest = std::min({draws, size, cap});
    first_ = lowest;
    if (highest < lowest) return;
    const std::int64_t others = population - size;
    const std::int64_t mode = std::clamp((draws + 1) * (size + 1) / (population + 2), lowest, highest);
    const double at_mode =
        std::exp(log_choose(size, mode) + log_choose(others, draws - mode) - log_choose(population, draws));
    if (at_mode < kNegligibleTerm) return;  // the largest term allowed by the cap
    double p = at_mode;
    std::int64_t k = mode;
    for (; k > lowest; --k) {  // P(k-1) / P(k)
      p *= static_cast<double>(k) * static_cast<double>(others - draws + k) /
           (static_cast<double>(size - k + 1) * static_cast<double>(draws - k + 1));
      if (p < kNegligibleTerm) break;
      below_.push_back(p);
    }
    first_ = mode - static_cast<std::int64_t>(below_.size());
    terms_.assign(below_.rbegin(), below_.rend());
    terms_.push_back(at_mode);
    p = at_mode;
    for (k = mode; k < highest; ++k) {  // P(k+1) / P(k)
      p *= static_cast<double>(size - k) * static_cast<double>(draws - k) /
           (static_cast<double>(k + 1) * static_cast<double>(others - draws + k + 1));
      if (p < kNegligibleTerm) break;
      terms_.push_back(p);
    }
  }

  // P(every class count <= s): classes drawn one after another, each a hypergeometric draw
  // from what is left; remaining[r] = chance that r draws remain.
  double all_at_most(std::int64_t s) {
    const std::int64_t m = draws_;
    std::vector<double> remaining(static_cast<std::size_t>(m + 1), 0.0);
    std::vector<double> next(remaining.size());
    remaining[m] = 1.0;
    std::int64_t population = population_;
    for (std::int64_t a : sizes_) {
      std::fill(next.begin(), next.end(), 0.0);
      for (std::int64_t r = 0; r <= m; ++r) {
        const double weight = remaining[r];
        if (weight < kNegligibleTerm) continue;
        law(population, a, r, s);
        for (std::size_t t = 0; t < terms_.size(); ++t) {
          next[r - first_ - static_cast<std::int64_t>(t)] += weight * terms_[t];
        }
      }
      remaining.swap(next);
      population -= a;
    }
    return remaining[0];
  }

  const std::vector<std::int64_t>& sizes_;
  std::int64_t draws_;
  const std::vector<double>& log_factorial_;
  std::int64_t population_ = 0;
  std::int64_t first_ = 0;
  std::vector<double> terms_, below_;
};

}  // namespace

Counts ContingencyTable::class_sizes() const { return counts.rowwise().sum(); }
Counts ContingencyTable::cluster_sizes() const { return counts.colwise().sum().transpose(); }

ContingencyTable contingency_table(std::span<const int> reference, std::span<const int> clusters) {
  if (reference.size() != clusters.size()) {
    throw std::invalid_argument("contingency_table: expected equal sizes, got " + std::to_string(reference.size()) +
                                " reference and " + std::to_string(clusters.size()) + " cluster labels");
  }
  if (reference.empty()) {
    throw std::invalid_argument("contingency_table: expected at least one item, got 0");
  }
  ContingencyTable table;
  table.classes = distinct_sorted(reference);
  table.clusters = distinct_sorted(clusters);
  table.counts.setZero(static_cast<Eigen::Index>(table.classes.size()),
                       static_cast<Eigen::Index>(table.clusters.size()));
  for (std::size_t i = 0; i < reference.size(); ++i) {
    ++table.counts(index_of(table.classes, reference[i]), index_of(table.clusters, clusters[i]));
  }
  return table;
}

double purity(const ContingencyTable& table) {
  const Counts majority = table.counts.colwise().maxCoeff().transpose();
  return static_cast<double>(majority.sum()) / static_cast<double>(table.item_count());
}

double chance_purity(const ContingencyTable& table) {
  const std::int64_t n = table.item_count();
  const std::vector<double> log_factorial = log_factorials(n);
  const Counts class_sizes = table.class_sizes();
  const std::vector<std::int64_t> sizes(class_sizes.data(), class_sizes.data() + class_sizes.size());
  const Counts cluster_sizes = table.cluster_sizes();
  double total = 0.0;
  for (Eigen::Index j = 0; j < cluster_sizes.size(); ++j) {
    total += ClusterDraw(sizes, cluster_sizes(j), log_factorial).expected_max();
  }
  return total / static_cast<double>(n);
}

double normalized_mutual_information(const ContingencyTable& table) {
  const auto classes = table.counts.rows();
  const auto clusters = table.counts.cols();
  if (classes == 1 && clusters == 1) return 1.0;  // neither labeling splits the data
  if (classes == 1 || clusters == 1) return 0.0;  // one has zero entropy, so MI = 0
  const double n = static_cast<double>(table.item_count());
  const Counts a = table.class_sizes();
  const Counts b = table.cluster_sizes();
  double mi = 0.0;
  for (Eigen::Index j = 0; j < clusters; ++j) {
    for (Eigen::Index i = 0; i < classes; ++i) {
      const auto nij = table.counts(i, j);
      if (nij == 0) continue;
      const double p = static_cast<double>(nij) / n;
      mi += p * (std::log(static_cast<double>(nij)) + std::log(n) - std::log(static_cast<double>(a(i))) -
                 std::log(static_cast<double>(b(j))));
    }
  }
  if (!(mi > 0.0)) return 0.0;
  return mi / (0.5 * (entropy(a, n) + entropy(b, n)));
}

double adjusted_rand_index(const ContingencyTable& table) {
  // Ordered pair counts: together in both, split by the reference only, etc.
  const Counts a = table.class_sizes();
  const Counts b = table.cluster_sizes();
  const std::int64_t n = table.item_count();
  std::int64_t sum_squares = 0, joined_by_reference = 0, joined_by_clusters = 0;
  for (Eigen::Index j = 0; j < table.counts.cols(); ++j) {
    for (Eigen::Index i = 0; i < table.counts.rows(); ++i) {
      const std::int64_t nij = table.counts(i, j);
      sum_squares += nij * nij;
      joined_by_reference += nij * a(i);
      joined_by_clusters += nij * b(j);
    }
  }
  const long double both = static_cast<long double>(sum_squares - n);
  const long double only_clusters = static_cast<long double>(joined_by_clusters - sum_squares);
  const long double only_reference = static_cast<long double>(joined_by_reference - sum_squares);
  const long double neither =
      static_cast<long double>(n) * n - only_clusters - only_reference - static_cast<long double>(sum_squares);
  if (only_clusters == 0 && only_reference == 0) return 1.0;
  // Numerator and denominator as exact as the wide type allows, one rounding each, then one
  // division: the arithmetic of scikit-learn's Python integers.
  const long double numerator = both * neither - only_reference * only_clusters;
  const long double denominator =
      (both + only_reference) * (only_reference + neither) + (both + only_clusters) * (only_clusters + neither);
  return 2.0 * static_cast<double>(numerator) / static_cast<double>(denominator);
}

int singleton_cluster_count(const ContingencyTable& table) {
  const Counts sizes = table.cluster_sizes();
  return static_cast<int>((sizes.array() == 1).count());
}

ClusteringAgreement compare_clusterings(std::span<const int> reference, std::span<const int> clusters) {
  const ContingencyTable table = contingency_table(reference, clusters);
  ClusteringAgreement agreement;
  agreement.item_count = table.item_count();
  agreement.class_count = static_cast<int>(table.classes.size());
  agreement.cluster_count = static_cast<int>(table.clusters.size());
  agreement.singleton_clusters = singleton_cluster_count(table);
  agreement.purity = purity(table);
  agreement.chance_purity = chance_purity(table);
  agreement.normalized_mutual_information = normalized_mutual_information(table);
  agreement.adjusted_rand_index = adjusted_rand_index(table);
  return agreement;
}

}  // namespace mv
