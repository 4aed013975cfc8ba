#pragma once
// Helpers shared by the manifold tests: designed inputs, a tiny CSV reader for fixtures
// (the engine test links no io), orthogonal Procrustes and rank correlation.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/sequences.hpp"

namespace mv::test {

inline PointMatrix random_points(Eigen::Index n, Eigen::Index dims, unsigned seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  PointMatrix p(n, dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < dims; ++j) p(i, j) = normal(rng);
  }
  return p;
}

/// Numbers separated by commas, one row per line (fixtures written by numpy.savetxt).
inline Eigen::MatrixXd read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<Eigen::Index>(rows[i].size()) != m.cols()) {
      throw std::runtime_error(path + ": ragged row " + std::to_string(i + 1));
    }
    for (size_t j = 0; j < rows[i].size(); ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return m;
}

/// `a` rotated/reflected onto `b` by the orthogonal R minimising ‖a·R − b‖ (no translation
/// or scaling: both are centred embeddings of the same distances).
inline Eigen::MatrixXd procrustes_align(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a.transpose() * b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return a * (svd.matrixU() * svd.matrixV().transpose());
}

/// Largest side of the bounding box.
inline double extent(const Eigen::MatrixXd& y) { return (y.colwise().maxCoeff() - y.colwise().minCoeff()).maxCoeff(); }

inline std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t m = i; m <= j; ++m) r[order[m]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  return r;
}

inline double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

/// Spearman's rank correlation (ties get mean ranks).
inline double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  return pearson(ranks(x), ranks(y));
}

/// Euclidean distance in long double, coordinate by coordinate: the neighbour oracle.
inline double brute_distance(const PointMatrix& p, Eigen::Index i, Eigen::Index j) {
  long double sum = 0;
  for (Eigen::Index c = 0; c < p.cols(); ++c) {
    const long double d = static_cast<long double>(p(i, c)) - p(j, c);
    sum += d * d;
  }
  return static_cast<double>(std::sqrt(sum));
}

/// (distance, index) of every admissible neighbour of i, sorted.
inline std::vector<std::pair<double, Eigen::Index>> brute_sorted(const PointMatrix& p, const SequenceLayout& layout,
                                                                 Eigen::Index i, int window) {
  std::vector<std::pair<double, Eigen::Index>> all;
  for (Eigen::Index j = 0; j < p.rows(); ++j) {
    if (std::abs(i - j) <= window && layout.sequence_of(i) == layout.sequence_of(j)) continue;
    all.emplace_back(brute_distance(p, i, j), j);
  }
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace mv::test
