// `motionvocab generate`: synthetic capture with ground truth (engine/generator/generator.hpp):
// DIR/<session>/<stream>.bvh, DIR/<session>/<stream>.labels.csv and DIR/labels.csv.

#include <spdlog/spdlog.h>
#include "engine/parallel/parallel_for.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/generator/generator.hpp"
#include "io/motion/bvh.hpp"
#include "jobs/cli/commands.hpp"

namespace mv::cli {

namespace {

struct GenerateArguments {
  std::string out_dir;
  GeneratorOptions options;
  std::vector<std::string> behaviors;
  int precision = 0;
};

constexpr const char* kLabelsHeader = "session,start_frame,end_frame,primitive,behavior\n";

// Ground-truth rows of one stream; `session` is "<session>/<stream>", the key the manual
// segmenter and the evaluation use for a stream of a multi-stream session.
std::string label_rows(const GeneratedStream& stream) {
  std::string rows;
  const std::string key = stream.session + "/" + stream.stream;
  for (const GroundTruthRange& r : stream.ranges) {
    rows += key + "," + std::to_string(r.start) + "," + std::to_string(r.end) + "," +
            std::string(to_string(r.primitive)) + "," + std::string(to_string(r.behavior)) + "\n";
  }
  return rows;
}

// Written beside the target and renamed over it, so a reader never sees half a file.
void write_text_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, path);
}

int run_generate_command(GenerateArguments& arguments) {
  GeneratorOptions& options = arguments.options;
  if (!arguments.behaviors.empty()) {
    options.behaviors.clear();
    for (const std::string& name : arguments.behaviors) {
      const auto kind = behavior_kind_from_string(name);
      if (!kind) throw UsageError("--behaviors: '" + name + "' is not one of reaching, punching, waving, circling");
      options.behaviors.push_back(*kind);
    }
  }
  if (const std::string why = options.Validate(); !why.empty()) throw UsageError(why);
  io::BvhWriteOptions bvh_options;
  bvh_options.precision = arguments.precision;
  if (const std::string why = bvh_options.Validate(); !why.empty()) throw UsageError("--precision: " + why);

  const std::filesystem::path out(arguments.out_dir);
  std::error_code error;
  for (int s = 0; s < options.sessions; ++s) {
    std::filesystem::create_directories(out / session_name(s, options.sessions), error);
    if (error)
      throw UsageError("--out: cannot create " + (out / session_name(s, options.sessions)).string() + ": " +
                       error.message());
  }

  // Streams in parallel, each written as soon as it is made (memory: one stream per
  // thread); the combined labels are assembled in (session, stream) order afterwards.
  const auto started = std::chrono::steady_clock::now();
  const int total = options.sessions * options.streams_per_session;
  std::vector<std::string> rows(static_cast<std::size_t>(total));
  std::vector<std::int64_t> frames(static_cast<std::size_t>(total), 0);
  std::vector<std::int64_t> primitives(static_cast<std::size_t>(total), 0);
  mv::parallel_for(0, total, [&](int i) {
    const int session = i / options.streams_per_session;
    const int stream = i % options.streams_per_session;
    const GeneratedStream generated = generate_stream(options, session, stream);
    const std::filesystem::path base = out / generated.session / generated.stream;
    io::write_bvh(generated.motion, base.string() + ".bvh", bvh_options);
    rows[static_cast<std::size_t>(i)] = label_rows(generated);
    write_text_file(base.string() + ".labels.csv", kLabelsHeader + rows[static_cast<std::size_t>(i)]);
    frames[static_cast<std::size_t>(i)] = generated.motion.frame_count();
    primitives[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(generated.ranges.size());
    spdlog::debug("generate: {}/{}: {} frames, {} primitives", generated.session, generated.stream,
                  generated.motion.frame_count(), generated.ranges.size());
  });
  std::string combined = kLabelsHeader;
  std::int64_t frame_total = 0, primitive_total = 0;
  for (int i = 0; i < total; ++i) {
    combined += rows[static_cast<std::size_t>(i)];
    frame_total += frames[static_cast<std::size_t>(i)];
    primitive_total += primitives[static_cast<std::size_t>(i)];
  }
  write_text_file(out / "labels.csv", combined);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  spdlog::info(
      "generate: {} session(s) × {} stream(s), {} frames at {} Hz ({:.1f} min), {} primitives -> {} ({:.2f} s)",
      options.sessions, options.streams_per_session, frame_total, options.fps,
      static_cast<double>(frame_total) / options.fps / 60.0, primitive_total, out.string(), seconds);
  spdlog::info(
      "generate: each folder is a session (labels.csv names session/stream): "
      "motionvocab ingest --archive A.h5 --grouping per_directory {}",
      out.string());
  return kOk;
}

}  // namespace

void add_generate_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  auto arguments = std::make_shared<GenerateArguments>();
  GeneratorOptions& o = arguments->options;
  CLI::App* command = app.add_subcommand(
      "generate", "Write synthetic upper-body capture made of known primitives and behaviors, with ground truth");
  command->add_option("--out", arguments->out_dir, "Output directory: <session>/<stream>.bvh, .labels.csv, labels.csv")
      ->required();
  command->add_option("--sessions", o.sessions, "Sessions")->capture_default_str();
  command->add_option("--streams", o.streams_per_session, "Streams per session")->capture_default_str();
  command->add_option("--minutes", o.minutes_per_stream, "Minutes per stream (the last behavior is finished)")
      ->capture_default_str();
  command->add_option("--fps", o.fps, "Frames per second (120 = CMU, 30 = the paper)")->capture_default_str();
  command->add_option("--seed", o.seed, "Seed; a stream depends only on it and its own indices")->capture_default_str();
  command->add_option("--noise", o.noise_deg, "Smooth noise, knot standard deviation in degrees")
      ->capture_default_str();
  command->add_option("--amplitude-variation", o.amplitude_variation, "Scale of the posture variation ranges (0..2)")
      ->capture_default_str();
  command->add_option("--speed-variation", o.speed_variation, "Duration factor range ±v (0..0.9)")
      ->capture_default_str();
  command->add_option("--hold-probability", o.hold_probability, "Chance of an idle hold after a behavior")
      ->capture_default_str();
  command
      ->add_option("--behaviors", arguments->behaviors, "Comma-separated subset of reaching,punching,waving,circling")
      ->delimiter(',');
  command->add_option("--precision", arguments->precision, "BVH significant digits; 0 = exact float32 round trip")
      ->capture_default_str();
  add_threads_option(*command, globals);
  command->callback([&action, arguments] { action = [arguments] { return run_generate_command(*arguments); }; });
}

}  // namespace mv::cli
