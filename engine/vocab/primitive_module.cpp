#include "engine/vocab/primitive_module.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engine/numeric/random.hpp"

namespace mv {

std::string PrimitiveSamplingOptions::Validate() const {
  if (std::string why = shepard.Validate(); !why.empty()) return "shepard." + why;
  std::ostringstream why;
  if (samples < 1) why << "samples = " << samples << "; violated: samples >= 1";
  return why.str();
}

Eigen::MatrixXd sample_points(const Eigen::MatrixXd& exemplar_coordinates, int samples, std::uint64_t seed) {
  const Eigen::Index m = exemplar_coordinates.rows();
  Eigen::MatrixXd points(samples, exemplar_coordinates.cols());
  std::mt19937_64 rng(seed);
  const int mix = static_cast<int>(std::min<Eigen::Index>(3, m));
  for (int s = 0; s < samples; ++s) {
    // Distinct exemplars: a partial Fisher-Yates shuffle of the first `mix` picks.
    int picks[3] = {0, 0, 0};
    for (int k = 0; k < mix; ++k) {
      bool fresh = false;
      while (!fresh) {
        picks[k] = static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(m)));
        fresh = std::find(picks, picks + k, picks[k]) == picks + k;
      }
    }
    double weight[3] = {0, 0, 0};
    double total = 0;
    for (int k = 0; k < mix; ++k) {
      weight[k] = -std::log(1.0 - uniform01(rng));  // Exp(1): normalised, a flat Dirichlet
      total += weight[k];
    }
    points.row(s).setZero();
    for (int k = 0; k < mix; ++k) points.row(s) += (weight[k] / total) * exemplar_coordinates.row(picks[k]);
  }
  return points;
}

namespace {

void check_values(const PrimitiveModule& module, Eigen::Index first, Eigen::Index count, const char* who) {
  const Eigen::MatrixXf& values = module.exemplar_vectors;
  if (module.sample_weights.cols() != values.rows() || first < 0 || count < 0 || first + count > values.cols()) {
    throw std::invalid_argument(std::string(who) + ": values [" + std::to_string(first) + ", " +
                                std::to_string(first + count) + ") of " + std::to_string(values.cols()) +
                                "; weights over " + std::to_string(module.sample_weights.cols()) + " exemplars, " +
                                std::to_string(values.rows()) + " exemplar vectors");
  }
}

// Values [first, first + count) of sample s: exemplar by exemplar in index order, in double
// (the sum ShepardInterpolator::combine forms). The one kernel behind both readers.
Eigen::VectorXf mix(const PrimitiveModule& module, Eigen::Index s, Eigen::Index first, Eigen::Index count) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(count);
  for (Eigen::Index e = 0; e < module.sample_weights.cols(); ++e) {
    const double w = module.sample_weights(s, e);
    if (w != 0.0) sum += w * module.exemplar_vectors.row(e).segment(first, count).transpose().cast<double>();
  }
  return sum.cast<float>();
}

}  // namespace

int distinct_sample_count(const PrimitiveModule& module) {
  std::vector<std::vector<double>> rows;
  for (Eigen::Index s = 0; s < module.sample_weights.rows(); ++s) {
    const Eigen::RowVectorXd row = module.sample_weights.row(s);
    rows.emplace_back(row.data(), row.data() + row.size());
  }
  std::sort(rows.begin(), rows.end());
  return static_cast<int>(std::unique(rows.begin(), rows.end()) - rows.begin());
}

Eigen::MatrixXf sample_values(const PrimitiveModule& module, Eigen::Index first, Eigen::Index count) {
  check_values(module, first, count, "sample_values");
  Eigen::MatrixXf out(module.sample_count(), count);
  for (Eigen::Index s = 0; s < out.rows(); ++s) out.row(s) = mix(module, s, first, count).transpose();
  return out;
}

Eigen::VectorXf sample_trajectory(const PrimitiveModule& module, int sample) {
  if (sample < 0 || sample >= module.sample_count()) {
    throw std::out_of_range("sample_trajectory: sample " + std::to_string(sample) + " of a primitive with " +
                            std::to_string(module.sample_count()) + " samples");
  }
  check_values(module, 0, module.exemplar_vectors.cols(), "sample_trajectory");
  return mix(module, sample, 0, module.exemplar_vectors.cols());
}

std::vector<PrimitiveModule> build_primitive_modules(const Eigen::MatrixXd& embedding,
                                                     const std::vector<int>& primitive_of, int primitive_count,
                                                     const Eigen::MatrixXf& segment_vectors,
                                                     const std::vector<double>& durations_s,
                                                     const PrimitiveSamplingOptions& options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  const Eigen::Index n = embedding.rows();
  if (static_cast<Eigen::Index>(primitive_of.size()) != n || segment_vectors.rows() != n ||
      static_cast<Eigen::Index>(durations_s.size()) != n) {
    throw std::invalid_argument("build_primitive_modules: expected " + std::to_string(n) +
                                " labels and segment vectors, got " + std::to_string(primitive_of.size()) + " and " +
                                std::to_string(segment_vectors.rows()));
  }
  std::vector<PrimitiveModule> modules(primitive_count);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int p = primitive_of[i];
    if (p < 0 || p >= primitive_count) throw std::invalid_argument("build_primitive_modules: label out of range");
    modules[p].exemplars.push_back(static_cast<int>(i));
  }
  mv::parallel_for(0, primitive_count, [&](int p) {
    PrimitiveModule& module = modules[p];
    const Eigen::Index m = static_cast<Eigen::Index>(module.exemplars.size());
    module.exemplar_coordinates.resize(m, embedding.cols());
    module.exemplar_vectors.resize(m, segment_vectors.cols());
    module.exemplar_durations_s.resize(m);
    for (Eigen::Index e = 0; e < m; ++e) {
      module.exemplar_coordinates.row(e) = embedding.row(module.exemplars[e]);
      module.exemplar_vectors.row(e) = segment_vectors.row(module.exemplars[e]);
      module.exemplar_durations_s[e] = durations_s[module.exemplars[e]];
    }
    module.sample_coordinates = sample_points(module.exemplar_coordinates, options.samples,
                                              derived_seed(options.seed, static_cast<std::uint64_t>(p)));
    const ShepardInterpolator shepard(module.exemplar_coordinates, module.exemplar_vectors, options.shepard);
    module.sample_weights.resize(options.samples, m);
    for (int s = 0; s < options.samples; ++s) {
      module.sample_weights.row(s) = shepard.weights(module.sample_coordinates.row(s).transpose()).transpose();
    }
    module.sample_durations_s = module.sample_weights * module.exemplar_durations_s;
  });
  return modules;
}

}  // namespace mv
