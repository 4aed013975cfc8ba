#include "engine/synth/synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engine/segment/spline.hpp"
#include "engine/numeric/random.hpp"

namespace mv {

std::string SynthesisOptions::Validate() const {
  if (std::string why = hop.Validate(); !why.empty()) return "hop." + why;
  std::ostringstream why;
  if (frames < 1) why << "frames = " << frames << "; violated: frames >= 1";
  else if (!(fps > 0) || !std::isfinite(fps)) why << "fps = " << fps << "; violated: fps > 0";
  else if (blend_frames < 0) why << "blend_frames = " << blend_frames << "; violated: blend_frames >= 0";
  else if (behavior < -1) why << "behavior = " << behavior << "; violated: behavior >= -1";
  else if (start_primitive < -1) why << "start_primitive = " << start_primitive << "; violated: start_primitive >= -1";
  return why.str();
}

std::string to_string(SynthesisStop stop) {
  return stop == SynthesisStop::reached_length ? "reached_length" : "no_candidates";
}

namespace {

// A sample as a normalized_frames × dofs matrix, mixed from the module's exemplars.
Eigen::MatrixXd sample_frames(const PrimitiveModule& module, int sample, int normalized_frames) {
  const Eigen::VectorXf trajectory = sample_trajectory(module, sample);
  const Eigen::Index dofs = trajectory.size() / normalized_frames;
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(trajectory.data(),
                                                                                                  normalized_frames, dofs)
      .cast<double>();
}

// The piece in output time: resampled from its normalised frames to its duration at fps.
Eigen::MatrixXd piece_frames(const PrimitiveModule& module, int sample, int normalized_frames, double fps) {
  const Eigen::MatrixXd normalized = sample_frames(module, sample, normalized_frames);
  const double duration = module.sample_durations_s.size() > sample ? module.sample_durations_s[sample] : 0.0;
  const int frames = std::max(2, static_cast<int>(std::lround(duration * fps)) + 1);
  const NotAKnotSpline spline(Eigen::VectorXd::LinSpaced(normalized_frames, 0.0, 1.0), normalized);
  return spline.evaluate(Eigen::VectorXd::LinSpaced(frames, 0.0, 1.0));
}

struct Candidate {
  int primitive;
  int sample;
  double weight;
  double hop;
};

}  // namespace

Synthesis synthesize(const Vocabulary& vocabulary, int normalized_frames, const SynthesisOptions& options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  if (vocabulary.behaviors.empty()) throw std::invalid_argument("synthesize: the vocabulary has no behaviors");
  std::mt19937_64 rng(options.seed);
  Synthesis out;

  // The behavior: given, or drawn among those whose components have some transition.
  if (options.behavior >= 0) {
    if (options.behavior >= static_cast<int>(vocabulary.behaviors.size())) {
      throw std::invalid_argument("synthesize: behavior " + std::to_string(options.behavior) + " does not exist; the vocabulary has " +
                                  std::to_string(vocabulary.behaviors.size()));
    }
    out.behavior = options.behavior;
  } else {
    out.behavior = static_cast<int>(uniform_index(rng, vocabulary.behaviors.size()));
  }
  const std::vector<int>& components = vocabulary.behaviors[out.behavior].components;
  int current = options.start_primitive;
  if (current >= 0 && !std::binary_search(components.begin(), components.end(), current)) {
    throw std::invalid_argument("synthesize: primitive " + std::to_string(current) + " is not a component of behavior " +
                                std::to_string(out.behavior));
  }
  if (current < 0) current = components[uniform_index(rng, components.size())];

  // The first piece: a random sample of the start primitive.
  const auto& start_module = vocabulary.primitives.at(current);
  int sample = static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(start_module.sample_count())));
  std::vector<Eigen::MatrixXd> pieces;
  pieces.push_back(piece_frames(start_module, sample, normalized_frames, options.fps));
  out.pieces.push_back({current, sample, 0, static_cast<int>(pieces.back().rows()), 0.0, 1.0});
  int length = static_cast<int>(pieces.back().rows());

  // Seam postures of the components' samples, once per call: each step then compares one
  // end posture with every start posture instead of unpacking whole samples.
  using Postures = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Index values = start_module.exemplar_vectors.cols();
  const Eigen::Index dofs = values / normalized_frames;
  std::vector<Postures> starts(vocabulary.primitives.size()), ends(vocabulary.primitives.size());
  for (int p : components) {
    starts[p] = sample_values(vocabulary.primitives[p], 0, dofs).cast<double>();
    ends[p] = sample_values(vocabulary.primitives[p], values - dofs, dofs).cast<double>();
  }
  const double hop_limit = options.hop.threshold_deg;
  while (length < options.frames) {
    std::vector<Candidate> candidates;
    double total = 0.0;
    for (int next : components) {
      const double probability = vocabulary.transitions(current, next);
      if (probability <= 0.0) continue;
      for (Eigen::Index s = 0; s < starts[next].rows(); ++s) {
        const double hop = std::sqrt((ends[current].row(sample) - starts[next].row(s)).squaredNorm() / static_cast<double>(dofs));
        if (hop <= hop_limit) {
          candidates.push_back({next, static_cast<int>(s), probability, hop});
          total += probability;
        }
      }
    }
    if (candidates.empty()) {
      out.stop = SynthesisStop::no_candidates;
      break;
    }
    // Draw by cumulative weight (ordered, so the draw is the same on every platform).
    const double target = uniform01(rng) * total;
    double cumulative = 0.0;
    std::size_t pick = candidates.size() - 1;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      cumulative += candidates[c].weight;
      if (target < cumulative) {
        pick = c;
        break;
      }
    }
    const Candidate& chosen = candidates[pick];
    Eigen::MatrixXd frames = piece_frames(vocabulary.primitives[chosen.primitive], chosen.sample, normalized_frames, options.fps);
    // The piece's first frame is the seam posture, already ended by the previous piece
    // (up to the hop): drop it so the seam is not a repeated frame.
    Eigen::MatrixXd appended = frames.bottomRows(frames.rows() - 1);
    if (options.blend_frames > 0) {
      const Eigen::RowVectorXd offset = pieces.back().bottomRows(1) - frames.topRows(1);
      const int blend = std::min<int>(options.blend_frames, static_cast<int>(appended.rows()));
      for (int f = 0; f < blend; ++f) appended.row(f) += (1.0 - static_cast<double>(f + 1) / (blend + 1)) * offset;
    }
    out.pieces.push_back({chosen.primitive, chosen.sample, length, length + static_cast<int>(appended.rows()), chosen.hop,
                          chosen.weight});
    length += static_cast<int>(appended.rows());
    pieces.push_back(std::move(appended));
    current = chosen.primitive;
    sample = chosen.sample;
  }

  const int total_frames = std::min(length, options.frames);
  out.frames.resize(total_frames, pieces.front().cols());
  int at = 0;
  for (const Eigen::MatrixXd& piece : pieces) {
    const int take = std::min<int>(static_cast<int>(piece.rows()), total_frames - at);
    if (take <= 0) break;
    out.frames.middleRows(at, take) = piece.topRows(take);
    at += take;
  }
  if (!out.pieces.empty()) out.pieces.back().end_frame = std::min(out.pieces.back().end_frame, total_frames);
  while (out.pieces.size() > 1 && out.pieces.back().start_frame >= total_frames) out.pieces.pop_back();
  return out;
}

}  // namespace mv
