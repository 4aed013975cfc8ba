#include "engine/generator/generator.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/generator/cmu_skeleton.hpp"
#include "engine/numeric/random.hpp"

namespace mv {
namespace {

// Standing pose of the legs, degrees (hips slightly flexed, knees soft) and of the root.
constexpr double kHipFlex = -4.0;
constexpr double kKneeFlex = 7.0;
constexpr double kAnkleFlex = -3.0;
constexpr double kHipsHeight = 17.2;  // skeleton units; legs of cmu_skeleton() are ~17.3 long
// Root and legs move less than the performing upper body.
constexpr double kLowerBodyNoiseShare = 1.0 / 3.0;
// Root position noise per degree of noise_deg, skeleton units.
constexpr double kRootNoiseUnitsPerDeg = 0.1;

std::string padded_name(const char* prefix, int index, int count) {
  int width = 2;
  for (int c = count; c >= 100; c /= 10) ++width;
  std::string number = std::to_string(index + 1);
  if (static_cast<int>(number.size()) < width) number.insert(0, static_cast<std::size_t>(width) - number.size(), '0');
  return prefix + number;
}

// Smooth noise: a Catmull-Rom spline (C1) through knots drawn uniformly with standard
// deviation sigma[c], one knot every `period_s`. Uniform knots: portable, and bounded, so
// the noise can never jump.
class SmoothNoise {
 public:
  SmoothNoise(int frames, double fps, double period_s, const Eigen::VectorXd& sigma, std::mt19937_64& rng)
      : frames_per_knot_(fps * period_s) {
    const int channels = static_cast<int>(sigma.size());
    const int knots = static_cast<int>(std::ceil(frames / frames_per_knot_)) + 4;
    knots_.resize(knots, channels);
    const double half_width = std::sqrt(3.0);  // U[-√3σ, √3σ] has standard deviation σ
    for (int i = 0; i < knots; ++i) {
      for (int c = 0; c < channels; ++c) knots_(i, c) = sigma[c] * half_width * (2.0 * uniform01(rng) - 1.0);
    }
  }

  /// Adds the noise of frame `f` to `q`.
  void add(int f, Eigen::Ref<Eigen::VectorXd> q) const {
    const double t = f / frames_per_knot_;
    const int i = static_cast<int>(std::floor(t));
    const double x = t - i;
    // Catmull-Rom basis weights of knots i .. i+3 (the segment runs from knot i+1 to i+2).
    const double w0 = 0.5 * x * (-1.0 + x * (2.0 - x));
    const double w1 = 0.5 * (2.0 + x * x * (-5.0 + 3.0 * x));
    const double w2 = 0.5 * x * (1.0 + x * (4.0 - 3.0 * x));
    const double w3 = 0.5 * x * x * (x - 1.0);
    q += (w0 * knots_.row(i) + w1 * knots_.row(i + 1) + w2 * knots_.row(i + 2) + w3 * knots_.row(i + 3)).transpose();
  }

 private:
  double frames_per_knot_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> knots_;
};

struct Performed {
  PrimitiveInstance instance;
  BehaviorKind behavior;
  int behavior_instance;
  int frames;
};

class StreamBuilder {
 public:
  StreamBuilder(const GeneratorOptions& options, std::mt19937_64& rng)
      : options_(options), rng_(rng), variation_{options.amplitude_variation, options.speed_variation} {
    current_ = sample_posture(PostureKind::kIdle, options.amplitude_variation, rng_);
  }

  void perform(BehaviorKind kind) {
    const BehaviorSpec& spec = behavior_spec(kind);
    const int cycles = spec.min_cycles + static_cast<int>(uniform_index(
                                             rng_, static_cast<std::uint64_t>(spec.max_cycles - spec.min_cycles + 1)));
    for (PrimitiveKind p : spec.entry) add(p, kind);
    for (int c = 0; c < cycles; ++c) {
      for (PrimitiveKind p : spec.cycle) add(p, kind);
    }
    for (PrimitiveKind p : spec.exit) add(p, kind);
    ++instances_;
  }

  int frames() const { return frames_; }
  std::vector<Performed>& performed() { return performed_; }

 private:
  void add(PrimitiveKind kind, BehaviorKind behavior) {
    PrimitiveInstance instance = perform_primitive(kind, current_, variation_, rng_);
    const int n = std::max(2, static_cast<int>(std::lround(instance.duration_s * options_.fps)));
    current_ = instance.end;
    performed_.push_back({std::move(instance), behavior, instances_, n});
    frames_ += n;
  }

  const GeneratorOptions& options_;
  std::mt19937_64& rng_;
  PrimitiveVariation variation_;
  Eigen::VectorXd current_;
  std::vector<Performed> performed_;
  int frames_ = 0;
  int instances_ = 0;
};

}  // namespace

std::string GeneratorOptions::Validate() const {
  std::ostringstream why;
  if (sessions < 1)
    why << "sessions = " << sessions << "; violated: sessions >= 1";
  else if (streams_per_session < 1)
    why << "streams_per_session = " << streams_per_session << "; violated: streams_per_session >= 1";
  else if (!(minutes_per_stream > 0 && std::isfinite(minutes_per_stream)))
    why << "minutes_per_stream = " << minutes_per_stream << "; violated: minutes_per_stream > 0";
  else if (!(fps >= 10 && fps <= 1000))
    why << "fps = " << fps << "; violated: 10 <= fps <= 1000";
  else if (!(noise_deg >= 0 && std::isfinite(noise_deg)))
    why << "noise_deg = " << noise_deg << "; violated: noise_deg >= 0";
  else if (!(noise_period_s > 0 && std::isfinite(noise_period_s)))
    why << "noise_period_s = " << noise_period_s << "; violated: noise_period_s > 0";
  else if (!(amplitude_variation >= 0 && amplitude_variation <= 2))
    why << "amplitude_variation = " << amplitude_variation << "; violated: 0 <= amplitude_variation <= 2";
  else if (!(speed_variation >= 0 && speed_variation <= 0.9))
    why << "speed_variation = " << speed_variation << "; violated: 0 <= speed_variation <= 0.9";
  else if (!(hold_probability >= 0 && hold_probability <= 1))
    why << "hold_probability = " << hold_probability << "; violated: 0 <= hold_probability <= 1";
  else if (behaviors.empty())
    why << "behaviors = []; violated: behaviors not empty";
  else {
    for (std::size_t i = 0; i < behaviors.size(); ++i) {
      if (behaviors[i] == BehaviorKind::kIdle) {
        why << "behaviors[" << i << "] = idle; violated: behaviors are reaching, punching, waving or circling "
            << "(idle holds come from hold_probability)";
        break;
      }
      if (std::find(behaviors.begin(), behaviors.begin() + static_cast<std::ptrdiff_t>(i), behaviors[i]) !=
          behaviors.begin() + static_cast<std::ptrdiff_t>(i)) {
        why << "behaviors[" << i << "] = " << to_string(behaviors[i]) << "; violated: no behavior listed twice";
        break;
      }
    }
  }
  return why.str();
}

std::string session_name(int index, int count) { return padded_name("session_", index, count); }
std::string stream_name(int index, int count) { return padded_name("stream_", index, count); }

GeneratedStream generate_stream(const GeneratorOptions& options, int session, int stream) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  if (session < 0 || session >= options.sessions || stream < 0 || stream >= options.streams_per_session) {
    throw std::invalid_argument("generate_stream: session " + std::to_string(session) + ", stream " +
                                std::to_string(stream) + " outside " + std::to_string(options.sessions) + " × " +
                                std::to_string(options.streams_per_session));
  }
  const std::uint64_t stream_seed =
      derived_seed(derived_seed(options.seed, static_cast<std::uint64_t>(session)), static_cast<std::uint64_t>(stream));
  // Separate generators for the sequence and the noise: changing the noise level leaves the
  // sequence of primitives unchanged.
  std::mt19937_64 rng(derived_seed(stream_seed, 0));
  std::mt19937_64 noise_rng(derived_seed(stream_seed, 1));

  // The sequence of behaviors and their primitives.
  const double target_frames = options.minutes_per_stream * 60.0 * options.fps;
  StreamBuilder builder(options, rng);
  int previous = -1;
  while (builder.frames() < target_frames) {
    std::vector<BehaviorKind> choices;
    for (BehaviorKind b : options.behaviors) {
      if (options.behaviors.size() == 1 || static_cast<int>(b) != previous) choices.push_back(b);
    }
    const BehaviorKind b = choices[uniform_index(rng, choices.size())];
    builder.perform(b);
    previous = static_cast<int>(b);
    if (uniform01(rng) < options.hold_probability) builder.perform(BehaviorKind::kIdle);
  }
  const std::vector<Performed>& performed = builder.performed();
  const int frame_count = builder.frames() + 1;  // + the last primitive's end posture

  GeneratedStream out;
  out.session = session_name(session, options.sessions);
  out.stream = stream_name(stream, options.streams_per_session);
  out.motion.skeleton = cmu_skeleton();
  out.motion.frame_time_s = 1.0 / options.fps;
  std::vector<int> first_frame(performed.size());
  int start = 0;
  for (std::size_t i = 0; i < performed.size(); ++i) {
    first_frame[i] = start;
    out.ranges.push_back({start, start + performed[i].frames, performed[i].instance.kind, performed[i].behavior,
                          performed[i].behavior_instance});
    start += performed[i].frames;
  }
  out.ranges.back().end = frame_count;

  // The standing lower body and the root's place in the room (per stream).
  Eigen::VectorXd base = Eigen::VectorXd::Zero(kCmuChannelCount);
  base[0] = 10.0 * (2.0 * uniform01(rng) - 1.0);
  base[1] = kHipsHeight;
  base[2] = 10.0 * (2.0 * uniform01(rng) - 1.0);
  base[4] = 360.0 * uniform01(rng) - 180.0;  // heading (Yrotation)
  for (int leg : {kLeftUpLeg, kRightUpLeg}) base[cmu_rotation_column(leg) + 2] = kHipFlex;
  for (int leg : {kLeftLeg, kRightLeg}) base[cmu_rotation_column(leg) + 2] = kKneeFlex;
  for (int leg : {kLeftFoot, kRightFoot}) base[cmu_rotation_column(leg) + 2] = kAnkleFlex;

  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(kCmuChannelCount, options.noise_deg);
  sigma.head(3).setConstant(kRootNoiseUnitsPerDeg * options.noise_deg);
  sigma.segment(3, cmu_rotation_column(kLowerBack) - 3).array() *= kLowerBodyNoiseShare;
  const SmoothNoise noise(frame_count, options.fps, options.noise_period_s, sigma, noise_rng);

  // Each primitive sampled at u = k / n for its n frames; the final frame is the last
  // primitive at u = 1. Frames are written once, straight into the float matrix.
  out.motion.frames.resize(frame_count, kCmuChannelCount);
  auto write = [&](const PrimitiveInstance& instance, double u, int f, Eigen::VectorXd& q) {
    primitive_posture(instance, u, q);
    q += base;
    if (options.noise_deg > 0) noise.add(f, q);
    out.motion.frames.row(f) = q.transpose().cast<float>();
  };
  mv::parallel_for(std::size_t{0}, performed.size(), [&](std::size_t i) {
    const Performed& p = performed[i];
    Eigen::VectorXd q(kCmuChannelCount);
    for (int k = 0; k < p.frames; ++k) write(p.instance, double(k) / p.frames, first_frame[i] + k, q);
  });
  Eigen::VectorXd q(kCmuChannelCount);
  write(performed.back().instance, 1.0, frame_count - 1, q);
  return out;
}

std::vector<GeneratedStream> generate_session(const GeneratorOptions& options, int session) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  std::vector<GeneratedStream> streams(static_cast<std::size_t>(options.streams_per_session));
  mv::parallel_for(0, options.streams_per_session,
                   [&](int t) { streams[static_cast<std::size_t>(t)] = generate_stream(options, session, t); });
  return streams;
}

}  // namespace mv
