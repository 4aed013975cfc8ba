// `motionvocab synth`: new motion from a session's behaviors, as BVH plus a JSON record.

#include <spdlog/spdlog.h>

#include <fmt/ranges.h>

#include "io/archive/archive.hpp"
#include "io/config/config.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/synth_stage.hpp"

namespace mv::cli {

void add_synth_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    std::string session;
    std::string output;
    std::string record;
    bool force = false;
    bool every_behavior = false;
    SynthesisOptions synthesis = io::SynthConfig{}.options;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("synth", "Synthesise motion from a behavior of a session's vocabulary");
  command->add_option("--archive", o->archive, "Archive (HDF5) with a derived vocabulary")->required();
  command->add_option("--session", o->session, "Session whose vocabulary to use")->required();
  command
      ->add_option("--behavior", o->synthesis.behaviors,
                   "Behavior index, or several (3,0,5) played in that order (default: one drawn from the seed)")
      ->delimiter(',');
  command->add_option("--primitive", o->synthesis.start_primitive, "Start primitive (a component of the behavior)");
  command->add_option("--frames", o->synthesis.frames, "Frames to synthesise (split evenly among several behaviors)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--frames-each", o->synthesis.frames_each,
                   "Frames of each behavior of a sequence (instead of --frames)")
      ->check(CLI::PositiveNumber);
  command->add_option("--fps", o->synthesis.fps, "Frame rate of the output")->check(CLI::PositiveNumber);
  command->add_option("--seed", o->synthesis.seed, "Seed of the draws (same seed, same bytes)");
  command->add_option("--blend", o->synthesis.blend_frames, "Frames to blend at each seam (0 = off, as the paper)")
      ->capture_default_str();
  command->add_flag("--strict", o->synthesis.strict,
                    "Stop at the first step without a transition candidate, as the paper (default: go on)");
  command->add_option("--hop", o->synthesis.hop.threshold_deg, "Hop threshold, degrees RMS over DOFs");
  command->add_option("--plant-feet", o->synthesis.plant_feet, "Hold feet on the floor still, moving the root instead")
      ->capture_default_str();
  command->add_flag("--every-behavior", o->every_behavior, "One stream per behavior into the directory given by -o");
  command
      ->add_option("-o,--output", o->output,
                   "Output BVH (a JSON record is written beside it; - = standard output), or a directory")
      ->required();
  command->add_option("--record", o->record, "Write the JSON record here instead (with -o -, the only record)");
  command->add_flag("--force", o->force, "Replace files that exist and were not written by synth");
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      const io::ArchiveReader archive(o->archive);
      try {
        if (o->every_behavior) {
          jobs::synthesize_every_behavior(archive, o->session, o->synthesis, o->output, o->force);
          return kOk;
        }
        const jobs::SynthesizedFile file =
            jobs::synthesize_to_file(archive, o->session, o->synthesis, {o->output, o->record, o->force});
        spdlog::info("{}: behavior {}, {} frames in {} pieces ({}) -> {}", o->session,
                     fmt::join(file.synthesis.behaviors, ","), file.synthesis.frames.rows(),
                     file.synthesis.pieces.size(), to_string(file.synthesis.stop), file.bvh_path);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      } catch (const io::ParseError& e) {
        spdlog::error("{}", e.what());
        return kInputRejected;
      }
      return kOk;
    };
  });
}

}  // namespace mv::cli
