#include "engine/cluster/k_means.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "engine/numeric/random.hpp"

namespace mv {

std::string KMeansOptions::Validate() const {
  if (restarts < 1) return "restarts = " + std::to_string(restarts) + "; violated: restarts >= 1";
  if (max_iterations < 1)
    return "max_iterations = " + std::to_string(max_iterations) + "; violated: max_iterations >= 1";
  return {};
}

namespace {

// k-means++ (Arthur & Vassilvitskii 2007): each further centre drawn with probability
// proportional to the squared distance to the nearest centre so far.
Eigen::MatrixXd seed_centres(const Eigen::MatrixXd& x, int k, std::mt19937_64& rng) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd centres(k, x.cols());
  centres.row(0) = x.row(static_cast<Eigen::Index>(uniform_index(rng, static_cast<std::uint64_t>(n))));
  Eigen::VectorXd nearest = (x.rowwise() - centres.row(0)).rowwise().squaredNorm();
  for (int c = 1; c < k; ++c) {
    const double total = nearest.sum();
    Eigen::Index pick = 0;
    if (total > 0.0) {
      const double target = uniform01(rng) * total;
      double cumulative = 0.0;
      pick = n - 1;
      for (Eigen::Index i = 0; i < n; ++i) {
        cumulative += nearest[i];
        if (cumulative > target) {
          pick = i;
          break;
        }
      }
    }
    centres.row(c) = x.row(pick);
    nearest = nearest.cwiseMin((x.rowwise() - centres.row(c)).rowwise().squaredNorm());
  }
  return centres;
}

// Nearest centre of row i (the first of equals) and its squared distance.
std::pair<int, double> nearest_centre(const Eigen::MatrixXd& x, Eigen::Index i, const Eigen::MatrixXd& centres) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    const double d = (x.row(i) - centres.row(c)).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(c);
    }
  }
  return {best, best_d};
}

KMeansResult lloyd(const Eigen::MatrixXd& x, Eigen::MatrixXd centres, int max_iterations) {
  const Eigen::Index n = x.rows();
  const int k = static_cast<int>(centres.rows());
  std::vector<int> label(static_cast<std::size_t>(n), -1);
  Eigen::VectorXd distance(n);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto [best, best_d] = nearest_centre(x, i, centres);
      distance[i] = best_d;
      if (label[static_cast<std::size_t>(i)] != best) changed = true;
      label[static_cast<std::size_t>(i)] = best;
    }
    if (!changed) break;
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, x.cols());
    std::vector<int> counts(static_cast<std::size_t>(k), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.row(label[static_cast<std::size_t>(i)]) += x.row(i);
      ++counts[static_cast<std::size_t>(label[static_cast<std::size_t>(i)])];
    }
    for (int c = 0; c < k; ++c) {
      if (counts[static_cast<std::size_t>(c)] > 0) {
        centres.row(c) = sums.row(c) / counts[static_cast<std::size_t>(c)];
      } else {
        // An emptied cluster takes the row farthest from its centre (the first such row).
        Eigen::Index far = 0;
        distance.maxCoeff(&far);
        centres.row(c) = x.row(far);
        distance[far] = 0.0;
      }
    }
  }
  // The labels and inertia of the centres returned (the loop may stop after moving them).
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto [best, best_d] = nearest_centre(x, i, centres);
    distance[i] = best_d;
    label[static_cast<std::size_t>(i)] = best;
  }
  KMeansResult r;
  r.inertia = distance.sum();
  // Number the clusters by first appearance so equal partitions give equal labels.
  std::vector<int> renumber(static_cast<std::size_t>(k), -1);
  int next = 0;
  for (int& l : label) {
    int& to = renumber[static_cast<std::size_t>(l)];
    if (to < 0) to = next++;
    l = to;
  }
  r.centres.resize(next, x.cols());
  for (int c = 0; c < k; ++c) {
    if (renumber[static_cast<std::size_t>(c)] >= 0)
      r.centres.row(renumber[static_cast<std::size_t>(c)]) = centres.row(c);
  }
  r.label = std::move(label);
  return r;
}

}  // namespace

KMeansResult k_means(const Eigen::MatrixXd& points, int k, const KMeansOptions& options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("KMeansOptions: " + why);
  if (k < 1 || k > points.rows()) {
    throw std::invalid_argument("k_means: k = " + std::to_string(k) + " for " + std::to_string(points.rows()) +
                                " points");
  }
  if (!points.allFinite()) throw std::invalid_argument("k_means: points must be finite");
  KMeansResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  for (int r = 0; r < options.restarts; ++r) {
    std::mt19937_64 rng(derived_seed(options.seed, static_cast<std::uint64_t>(r)));
    KMeansResult run = lloyd(points, seed_centres(points, k, rng), options.max_iterations);
    if (run.inertia < best.inertia) best = std::move(run);
  }
  return best;
}

double mean_silhouette(const Eigen::MatrixXd& points, const std::vector<int>& label, const std::vector<int>& sample) {
  const Eigen::Index n = points.rows();
  if (static_cast<Eigen::Index>(label.size()) != n) throw std::invalid_argument("mean_silhouette: one label per row");
  if (std::any_of(label.begin(), label.end(), [](int l) { return l < 0; })) {
    throw std::invalid_argument("mean_silhouette: labels must be >= 0");
  }
  const int k = label.empty() ? 0 : *std::max_element(label.begin(), label.end()) + 1;
  std::vector<int> size(static_cast<std::size_t>(k), 0);
  for (int l : label) ++size[static_cast<std::size_t>(l)];
  if (std::count_if(size.begin(), size.end(), [](int c) { return c > 0; }) < 2) {
    throw std::invalid_argument("mean_silhouette: needs at least two non-empty clusters");
  }
  if (std::any_of(sample.begin(), sample.end(), [n](int i) { return i < 0 || i >= n; })) {
    throw std::invalid_argument("mean_silhouette: a sampled row outside the points");
  }
  std::vector<int> rows = sample;
  if (rows.empty()) {
    rows.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) rows[static_cast<std::size_t>(i)] = static_cast<int>(i);
  }
  double total = 0.0;
  std::vector<double> sum(static_cast<std::size_t>(k));
  for (int i : rows) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (Eigen::Index j = 0; j < n; ++j)
      sum[static_cast<std::size_t>(label[static_cast<std::size_t>(j)])] += (points.row(i) - points.row(j)).norm();
    const int own = label[static_cast<std::size_t>(i)];
    if (size[static_cast<std::size_t>(own)] < 2) continue;  // s(i) = 0
    const double a = sum[static_cast<std::size_t>(own)] / (size[static_cast<std::size_t>(own)] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c) {
      if (c != own && size[static_cast<std::size_t>(c)] > 0)
        b = std::min(b, sum[static_cast<std::size_t>(c)] / size[static_cast<std::size_t>(c)]);
    }
    const double m = std::max(a, b);
    if (m > 0.0) total += (b - a) / m;
  }
  return total / static_cast<double>(rows.size());
}

}  // namespace mv
