// The generated streams themselves: options, ground truth that tiles the stream and follows
// the grammar, continuity (bounded steps, derived from the trajectory formulas), noise of the
// advertised size, BVH round trip and determinism.

#include "engine/generator/generator.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/generator/cmu_skeleton.hpp"
#include "engine/segment/segmentation.hpp"
#include "generated_session.hpp"
#include "io/motion/bvh.hpp"

namespace mv {
namespace {

GeneratorOptions short_options(std::uint64_t seed = 1) {
  GeneratorOptions o;
  o.minutes_per_stream = 0.5;
  o.seed = seed;
  return o;
}

TEST(GeneratorOptions, DefaultsAreValidAndEachBadFieldIsNamed) {
  EXPECT_EQ(GeneratorOptions{}.Validate(), "");
  auto message = [](auto change) {
    GeneratorOptions o;
    change(o);
    return o.Validate();
  };
  EXPECT_EQ(message([](auto& o) { o.sessions = 0; }), "sessions = 0; violated: sessions >= 1");
  EXPECT_EQ(message([](auto& o) { o.streams_per_session = -1; }),
            "streams_per_session = -1; violated: streams_per_session >= 1");
  EXPECT_EQ(message([](auto& o) { o.minutes_per_stream = 0; }),
            "minutes_per_stream = 0; violated: minutes_per_stream > 0");
  EXPECT_EQ(message([](auto& o) { o.fps = 5; }), "fps = 5; violated: 10 <= fps <= 1000");
  EXPECT_EQ(message([](auto& o) { o.noise_deg = -1; }), "noise_deg = -1; violated: noise_deg >= 0");
  EXPECT_EQ(message([](auto& o) { o.noise_period_s = 0; }), "noise_period_s = 0; violated: noise_period_s > 0");
  EXPECT_EQ(message([](auto& o) { o.amplitude_variation = 3; }),
            "amplitude_variation = 3; violated: 0 <= amplitude_variation <= 2");
  EXPECT_EQ(message([](auto& o) { o.speed_variation = 1; }),
            "speed_variation = 1; violated: 0 <= speed_variation <= 0.9");
  EXPECT_EQ(message([](auto& o) { o.hold_probability = 1.5; }),
            "hold_probability = 1.5; violated: 0 <= hold_probability <= 1");
  EXPECT_EQ(message([](auto& o) { o.behaviors.clear(); }), "behaviors = []; violated: behaviors not empty");
  EXPECT_EQ(message([](auto& o) { o.behaviors = {BehaviorKind::kIdle}; }).rfind("behaviors[0] = idle; violated:", 0),
            0u);
  EXPECT_EQ(message([](auto& o) {
              o.behaviors = {BehaviorKind::kWaving, BehaviorKind::kWaving};
            }),
            "behaviors[1] = waving; violated: no behavior listed twice");
  EXPECT_THROW(generate_stream(GeneratorOptions{}, 1, 0), std::invalid_argument);
  GeneratorOptions bad;
  bad.fps = 0;
  EXPECT_THROW(generate_stream(bad, 0, 0), std::invalid_argument);
}

TEST(Generator, NamesSortInOrder) {
  EXPECT_EQ(session_name(0, 1), "session_01");
  EXPECT_EQ(stream_name(11, 12), "stream_12");
  EXPECT_EQ(session_name(4, 150), "session_005");
  EXPECT_LT(stream_name(8, 10), stream_name(9, 10));
}

// The ranges tile the stream, and inside every behavior performance the primitives are
// the behavior's grammar: entry, a whole number of cycles within its range, exit.
TEST(Generator, GroundTruthTilesTheStreamAndFollowsTheGrammar) {
  for (double fps : {120.0, 30.0}) {
    GeneratorOptions o = short_options();
    o.fps = fps;
    const GeneratedStream s = generate_stream(o, 0, 0);
    ASSERT_FALSE(s.ranges.empty());
    EXPECT_EQ(s.session, "session_01");
    EXPECT_EQ(s.stream, "stream_01");
    EXPECT_DOUBLE_EQ(s.motion.frame_time_s, 1.0 / fps);
    EXPECT_EQ(s.motion.frames.cols(), kCmuChannelCount);
    EXPECT_EQ(s.ranges.front().start, 0);
    EXPECT_EQ(s.ranges.back().end, s.motion.frame_count());
    EXPECT_GE(s.motion.frame_count(), o.minutes_per_stream * 60 * fps);
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      EXPECT_GE(s.ranges[i].end - s.ranges[i].start, 2);
      if (i > 0) {
        EXPECT_EQ(s.ranges[i].start, s.ranges[i - 1].end);
      }
    }
    // Group by behavior performance and check each against its spec.
    std::size_t i = 0;
    int performances = 0;
    BehaviorKind previous = BehaviorKind::kIdle;
    while (i < s.ranges.size()) {
      const int instance = s.ranges[i].behavior_instance;
      EXPECT_EQ(instance, performances);
      const BehaviorKind behavior = s.ranges[i].behavior;
      std::vector<PrimitiveKind> performed;
      for (; i < s.ranges.size() && s.ranges[i].behavior_instance == instance; ++i) {
        EXPECT_EQ(s.ranges[i].behavior, behavior);
        performed.push_back(s.ranges[i].primitive);
      }
      const BehaviorSpec& spec = behavior_spec(behavior);
      const std::size_t fixed = spec.entry.size() + spec.exit.size();
      ASSERT_GE(performed.size(), fixed + spec.cycle.size());
      ASSERT_EQ((performed.size() - fixed) % spec.cycle.size(), 0u);
      const int cycles = static_cast<int>((performed.size() - fixed) / spec.cycle.size());
      EXPECT_GE(cycles, spec.min_cycles);
      EXPECT_LE(cycles, spec.max_cycles);
      std::vector<PrimitiveKind> expected = spec.entry;
      for (int c = 0; c < cycles; ++c) expected.insert(expected.end(), spec.cycle.begin(), spec.cycle.end());
      expected.insert(expected.end(), spec.exit.begin(), spec.exit.end());
      EXPECT_EQ(performed, expected) << "behavior " << to_string(behavior) << " performance " << instance;
      // Never the same (non-idle) behavior twice in a row.
      if (behavior != BehaviorKind::kIdle) {
        EXPECT_NE(behavior, previous);
      }
      if (behavior != BehaviorKind::kIdle) previous = behavior;
      ++performances;
    }
    // Consecutive primitives also follow the grammar across behaviors.
    for (std::size_t r = 0; r + 1 < s.ranges.size(); ++r) {
      const auto allowed = test::grammar_successors(s.ranges[r].primitive);
      EXPECT_NE(std::find(allowed.begin(), allowed.end(), s.ranges[r + 1].primitive), allowed.end())
          << to_string(s.ranges[r].primitive) << " -> " << to_string(s.ranges[r + 1].primitive);
    }
    std::printf("[ generator, %.0f Hz ] 0.5 min: %d frames, %zu primitives in %d behavior performances\n", fps,
                s.motion.frame_count(), s.ranges.size(), performances);
  }
}

// Continuity, from the formulas: within a min-jerk primitive of n frames a channel moving by
// Δ changes per frame by at most σ'max·(|Δ| + π|b|)/n with σ'max = 1.875 and |b| <= 0.15|Δ|
// (the bump's slope π sin(2πσ) is at most π). A circle adds its loop, 2πr/n per frame on the
// two upper-arm channels it drives (r <= 20). Without noise every step, including the one
// into the next primitive (whose first frame is this one's end), must respect that bound.
TEST(Generator, ConsecutiveFramesNeverJump) {
  GeneratorOptions o = short_options(4);
  o.noise_deg = 0;
  const GeneratedStream s = generate_stream(o, 0, 0);
  const FrameMatrix& f = s.motion.frames;
  const int arm = cmu_rotation_column(kRightArm);
  double largest_step = 0, largest_seam_step = 0;
  for (const GroundTruthRange& r : s.ranges) {
    const int n = r.end - r.start - (r.end == s.motion.frame_count() ? 1 : 0);
    const int last = std::min(r.start + n, s.motion.frame_count() - 1);
    for (int c = 3; c < kCmuChannelCount; ++c) {
      const double travel = std::abs(double(f(last, c)) - f(r.start, c));
      double bound = 1.875 * (1 + 0.15 * M_PI) * travel / n;
      if (r.primitive == PrimitiveKind::kCircle && (c == arm || c == arm + 1)) bound = travel / n + 2 * M_PI * 20.0 / n;
      for (int k = r.start; k < last; ++k) {
        const double step = std::abs(double(f(k + 1, c)) - f(k, c));
        EXPECT_LE(step, bound + 1e-4) << to_string(r.primitive) << " channel " << c << " frame " << k;
        largest_step = std::max(largest_step, step);
        // At a seam between two rest-to-rest primitives the velocity is ~0.
        if (k + 1 == last && r.primitive != PrimitiveKind::kCircle)
          largest_seam_step = std::max(largest_seam_step, step);
      }
    }
  }
  std::printf("[ continuity ] noise-free: largest step %.3f deg/frame, largest step into a seam %.4f deg\n",
              largest_step, largest_seam_step);
  EXPECT_LT(largest_step, 10.0);  // 1200 deg/s: a fast punch, not a jump
  EXPECT_LT(largest_seam_step, 0.1);

  // With noise, the noise's own bound adds: a Catmull-Rom segment through knots bounded by
  // A = √3σ has slope at most 0.5(2A + 2·12A + 3·8A) = 25A per knot period.
  GeneratorOptions noisy = short_options(4);
  const GeneratedStream t = generate_stream(noisy, 0, 0);
  ASSERT_EQ(t.motion.frame_count(), s.motion.frame_count());  // same sequence: noise has its own generator
  const double noise_step = 25 * std::sqrt(3.0) * noisy.noise_deg / (noisy.noise_period_s * noisy.fps);
  for (int c = 3; c < kCmuChannelCount; ++c) {
    for (int k = 0; k + 1 < t.motion.frame_count(); ++k) {
      const double clean = std::abs(double(f(k + 1, c)) - f(k, c));
      const double step = std::abs(double(t.motion.frames(k + 1, c)) - t.motion.frames(k, c));
      ASSERT_LE(step, clean + noise_step + 1e-4) << "channel " << c << " frame " << k;
    }
  }
}

// The noise has the advertised size: the variance of a Catmull-Rom spline through iid knots
// of variance σ² averages σ²·∫₀¹ Σᵢ wᵢ(x)² dx over a knot interval (wᵢ: the four basis weights),
// computed here by quadrature; lower-body channels get a third of σ.
TEST(Generator, NoiseHasTheAdvertisedSize) {
  GeneratorOptions clean = short_options(6);
  clean.minutes_per_stream = 2;
  clean.noise_deg = 0;
  GeneratorOptions noisy = clean;
  noisy.noise_deg = 0.8;
  const GeneratedStream a = generate_stream(clean, 0, 0);
  const GeneratedStream b = generate_stream(noisy, 0, 0);
  ASSERT_EQ(a.motion.frame_count(), b.motion.frame_count());
  double mean_square_weights = 0;
  const int steps = 10000;
  for (int i = 0; i < steps; ++i) {
    const double x = (i + 0.5) / steps;
    const double w0 = 0.5 * (-x + 2 * x * x - x * x * x), w1 = 0.5 * (2 - 5 * x * x + 3 * x * x * x);
    const double w2 = 0.5 * (x + 4 * x * x - 3 * x * x * x), w3 = 0.5 * (-x * x + x * x * x);
    mean_square_weights += (w0 * w0 + w1 * w1 + w2 * w2 + w3 * w3) / steps;
  }
  auto measured_sd = [&](int first, int last) {
    double sum = 0, sum2 = 0;
    long n = 0;
    for (int c = first; c < last; ++c) {
      for (int k = 0; k < a.motion.frame_count(); ++k) {
        const double d = double(b.motion.frames(k, c)) - a.motion.frames(k, c);
        sum += d;
        sum2 += d * d;
        ++n;
      }
    }
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  const double expected_upper = noisy.noise_deg * std::sqrt(mean_square_weights);
  const double upper = measured_sd(cmu_rotation_column(kLowerBack), kCmuChannelCount);
  const double lower = measured_sd(cmu_rotation_column(kLHipJoint), cmu_rotation_column(kLowerBack));
  std::printf("[ noise ] knot sd %.2f: upper body %.4f deg (expected %.4f), lower body %.4f (expected %.4f)\n",
              noisy.noise_deg, upper, expected_upper, lower, expected_upper / 3);
  EXPECT_NEAR(upper, expected_upper, 0.03 * expected_upper);
  EXPECT_NEAR(lower, expected_upper / 3, 0.05 * expected_upper / 3);
}

TEST(Generator, FirstFrameIsMotionNotAReferencePose) {
  const GeneratedStream s = generate_stream(short_options(), 0, 0);
  EXPECT_EQ(first_motion_frame(s.motion), 0);
}

TEST(Generator, BvhRoundTripIsExact) {
  const GeneratedStream s = generate_stream(short_options(2), 0, 0);
  const Motion back = io::parse_bvh(io::format_bvh(s.motion), "generated.bvh");
  ASSERT_EQ(back.skeleton.joint_count(), s.motion.skeleton.joint_count());
  for (int j = 0; j < back.skeleton.joint_count(); ++j) {
    const Joint& x = s.motion.skeleton.joints[j];
    const Joint& y = back.skeleton.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.channels, y.channels);
    EXPECT_EQ(x.offset, y.offset);
    EXPECT_EQ(x.end_site.has_value(), y.end_site.has_value());
    if (x.end_site && y.end_site) {
      EXPECT_EQ(*x.end_site, *y.end_site);
    }
  }
  EXPECT_DOUBLE_EQ(back.frame_time_s, s.motion.frame_time_s);
  ASSERT_EQ(back.frames.rows(), s.motion.frames.rows());
  EXPECT_EQ(back.frames, s.motion.frames);
  EXPECT_EQ(resolve_profile(back.skeleton, io::builtin_profiles()).name, "motionbuilder");
}

TEST(Generator, SameSeedSameBytesDifferentSeedDifferentBytes) {
  const std::string a = io::format_bvh(generate_stream(short_options(7), 0, 0).motion);
  const std::string b = io::format_bvh(generate_stream(short_options(7), 0, 0).motion);
  const std::string c = io::format_bvh(generate_stream(short_options(8), 0, 0).motion);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // One thread or many: the same bytes.
  std::string single;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single = io::format_bvh(generate_stream(short_options(7), 0, 0).motion);
  }
  EXPECT_EQ(a, single);
}

// A stream depends on the seed and its own (session, stream) index only: not on how many
// sessions or streams are generated with it. Different streams differ.
TEST(Generator, StreamsAreIndependentOfTheirCompany) {
  GeneratorOptions big = short_options(3);
  big.sessions = 3;
  big.streams_per_session = 2;
  GeneratorOptions small = short_options(3);
  small.sessions = 2;
  small.streams_per_session = 2;
  const std::vector<GeneratedStream> session = generate_session(big, 1);
  ASSERT_EQ(session.size(), 2u);
  EXPECT_EQ(session[1].motion.frames, generate_stream(small, 1, 1).motion.frames);
  EXPECT_EQ(session[1].session, "session_02");
  EXPECT_EQ(session[1].stream, "stream_02");
  const bool same = session[0].motion.frames.rows() == session[1].motion.frames.rows() &&
                    session[0].motion.frames == session[1].motion.frames;
  EXPECT_FALSE(same);
}

TEST(Generator, PureReachingStreamHasOnlyReachOutAndReturn) {
  GeneratorOptions o = short_options();
  o.behaviors = {BehaviorKind::kReaching};
  o.hold_probability = 0;
  const GeneratedStream s = generate_stream(o, 0, 0);
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    EXPECT_EQ(s.ranges[i].primitive, i % 2 == 0 ? PrimitiveKind::kReachOut : PrimitiveKind::kReachReturn);
    EXPECT_EQ(s.ranges[i].behavior, BehaviorKind::kReaching);
  }
}

TEST(Generator, TenMinutesAt120HzTiming) {
  GeneratorOptions o;
  o.minutes_per_stream = 10;
  const auto t0 = std::chrono::steady_clock::now();
  const GeneratedStream s = generate_stream(o, 0, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing ] 10 min at 120 Hz: %d frames, %zu primitives, generated in %.3f s\n", s.motion.frame_count(),
              s.ranges.size(), seconds);
  EXPECT_GE(s.motion.frame_count(), 72000);
}

}  // namespace
}  // namespace mv
