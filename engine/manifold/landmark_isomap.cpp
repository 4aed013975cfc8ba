#include "engine/manifold/landmark_isomap.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/manifold/internal/path_search.hpp"

namespace mv {

std::string LandmarkOptions::Validate() const {
  if (landmarks < 3) return "landmarks = " + std::to_string(landmarks) + "; violated: landmarks >= 3";
  return "";
}

std::vector<Eigen::Index> maxmin_landmarks(const NeighborhoodGraph& graph, Eigen::Index m, std::uint64_t seed,
                                           Eigen::MatrixXd* distances) {
  const Eigen::Index n = graph.vertex_count();
  m = std::min(m, n);
  // SplitMix64 of the seed picks the first landmark.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  std::vector<Eigen::Index> chosen;
  chosen.reserve(static_cast<size_t>(m));
  Eigen::Index next = static_cast<Eigen::Index>(z % static_cast<std::uint64_t>(n));
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  if (distances) distances->resize(m, n);
  internal::PathSearch search(n);
  for (Eigen::Index l = 0; l < m; ++l) {
    chosen.push_back(next);
    search.from_source(graph, next);
    const std::vector<double>& d = search.distance();
    for (Eigen::Index v = 0; v < n; ++v) {
      if (!std::isfinite(d[static_cast<size_t>(v)])) {
        throw std::invalid_argument("landmark_isomap: the neighbourhood graph is disconnected (vertex " +
                                    std::to_string(v) + " unreachable from landmark " + std::to_string(next) +
                                    "); raise k or join the components");
      }
      nearest[static_cast<size_t>(v)] = std::min(nearest[static_cast<size_t>(v)], d[static_cast<size_t>(v)]);
      if (distances) (*distances)(l, v) = d[static_cast<size_t>(v)];
    }
    next = static_cast<Eigen::Index>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
  }
  return chosen;
}

LandmarkResult landmark_isomap(const NeighborhoodGraph& graph, const LandmarkOptions& options, const MdsOptions& mds) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("LandmarkOptions: " + why);
  if (const std::string why = mds.Validate(); !why.empty()) throw std::invalid_argument("MdsOptions: " + why);
  const Eigen::Index n = graph.vertex_count();
  const Eigen::Index m = std::min<Eigen::Index>(options.landmarks, n);
  const Eigen::Index d = mds.dims;
  if (m < d + 2) {
    throw std::invalid_argument("landmark_isomap: " + std::to_string(m) + " landmarks for " + std::to_string(d) +
                                " dimensions; need at least dims + 2");
  }
  LandmarkResult result;
  result.landmarks = maxmin_landmarks(graph, m, options.seed, &result.landmark_distances);
  const Eigen::MatrixXd& dl = result.landmark_distances;  // m × N
  // Landmark MDS: B = −½·H·Δ·H over the m × m squared distances (symmetrised: the two
  // directions of a path can differ in the last bit).
  Eigen::MatrixXd delta(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const double a = dl(i, result.landmarks[static_cast<size_t>(j)]);
      const double b = dl(j, result.landmarks[static_cast<size_t>(i)]);
      const double s = std::min(a, b);
      delta(i, j) = s * s;
    }
  }
  // Weights: each point counts for its nearest landmark (first on ties), or 1/m each.
  Eigen::VectorXd& w = result.weights;
  if (options.weights == LandmarkWeights::uniform) {
    w = Eigen::VectorXd::Constant(m, 1.0 / static_cast<double>(m));
  } else {
    std::vector<Eigen::Index> owner(static_cast<size_t>(n));
    mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 1024), [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index a = r.begin(); a != r.end(); ++a) {
        Eigen::Index best = 0;
        for (Eigen::Index l = 1; l < m; ++l) {
          if (dl(l, a) < dl(best, a)) best = l;
        }
        owner[static_cast<size_t>(a)] = best;
      }
    });
    Eigen::VectorXd count = Eigen::VectorXd::Zero(m);
    for (const Eigen::Index l : owner) count[l] += 1.0;  // whole numbers: exact in any order
    w = count / static_cast<double>(n);
  }
  // B_w = −½·(Δ − δ̄ 1ᵀ − 1 δ̄ᵀ + wᵀΔw), δ̄ = Δw; the eigenproblem is W^½ B_w W^½.
  const Eigen::VectorXd mean_delta = delta * w;  // δ̄
  const double grand = w.dot(mean_delta);
  const Eigen::VectorXd root_w = w.cwiseSqrt();
  Eigen::MatrixXd b(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      b(i, j) = -0.5 * (delta(i, j) - mean_delta[i] - mean_delta[j] + grand) * root_w[i] * root_w[j];
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b);
  if (eig.info() != Eigen::Success) {
    result.summary.status = EigenSolverStatus::numerical_issue;
    result.summary.message = "landmark eigensolve failed";
    return result;
  }
  // Eigen sorts ascending: the top d are the last columns, largest first.
  result.eigenvalues.resize(d);
  Eigen::MatrixXd v(m, d);
  for (Eigen::Index c = 0; c < d; ++c) {
    result.eigenvalues[c] = static_cast<double>(n) * eig.eigenvalues()[m - 1 - c];
    v.col(c) = eig.eigenvectors().col(m - 1 - c);
  }
  // Rows Λ^{−½} Uᵀ W^½ (dimensions with λ ≤ 0 triangulate to 0).
  Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(d, m);
  for (Eigen::Index c = 0; c < d; ++c) {
    const double lambda = eig.eigenvalues()[m - 1 - c];
    if (lambda > 0) pinv.row(c) = v.col(c).cwiseProduct(root_w).transpose() / std::sqrt(lambda);
  }
  result.embedding.resize(n, d);
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 256), [&](const tbb::blocked_range<Eigen::Index>& r) {
    Eigen::VectorXd gap(m);
    for (Eigen::Index a = r.begin(); a != r.end(); ++a) {
      for (Eigen::Index l = 0; l < m; ++l) gap[l] = mean_delta[l] - dl(l, a) * dl(l, a);
      result.embedding.row(a) = (0.5 * (pinv * gap)).transpose();
    }
  });
  internal::fix_column_signs(result.embedding);
  result.summary.status = EigenSolverStatus::converged;
  result.summary.message.clear();
  result.summary.iterations = 0;
  result.summary.matrix_vector_products = 0;
  result.summary.lanczos_vectors = m;
  return result;
}

}  // namespace mv
