// `motionvocab segment` and `motionvocab derive`: the archive stages that read what the
// previous stage wrote and skip sessions whose stored stamp is current.

#include <spdlog/spdlog.h>

#include <functional>

#include "io/archive/archive.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/global_derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv::cli {

namespace {

using StageRunner =
    std::function<jobs::StageSummary(io::ArchiveWriter&, const io::Config&, const std::vector<std::string>&, bool)>;

void add_stage_command(CLI::App& app, GlobalOptions& globals, Action& action, const char* name, const char* description,
                       const char* verb, StageRunner run, StageRunner global_run = nullptr) {
  struct Options {
    std::string archive;
    std::vector<std::string> sessions;
    bool force = false;
    bool global = false;
    bool auto_select = false;
    ConfigOptions config;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(name, description);
  command->add_option("--archive", o->archive, "Archive (HDF5)")->required();
  command->add_option("--session", o->sessions, "Only these sessions (repeatable; default all)");
  command->add_flag("--force", o->force, "Recompute even when the stored result is up to date");
  if (global_run) {
    command
        ->add_flag("--global", o->global,
                   "One vocabulary across all sessions, under /vocab/_global (the config's global: section)")
        ->excludes("--session");
    command->add_flag("--auto", o->auto_select,
                      "Choose k, dimensions and separations from the data (derive.auto: true; evidence in the summary; "
                      "experimental, see docs/hours-scale.md)");
  }
  add_config_options(*command, o->config);
  add_threads_option(*command, globals);
  command->callback([o, &action, name, verb, run, global_run] {
    action = [o, name, verb, run, global_run]() -> int {
      io::Config config = load_command_config(o->config);
      if (o->auto_select) config.derive.auto_select = true;
      io::ArchiveWriter archive(o->archive, std::string("motionvocab ") + MV_VERSION);
      const jobs::StageSummary summary =
          o->global ? global_run(archive, config, {}, o->force) : run(archive, config, o->sessions, o->force);
      spdlog::info("{}: {}", name, summary.BriefReport(verb));
      return summary.failed > 0 ? kInputRejected : kOk;
    };
  });
}

}  // namespace

void add_segment_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  add_stage_command(app, globals, action, "segment", "Segment streams (KCS) and normalise segments in time",
                    "segmented", jobs::run_segment_stage);
}

void add_derive_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  add_stage_command(app, globals, action, "derive",
                    "Derive primitives, behaviors and transitions from segmented sessions", "derived",
                    jobs::run_derive_stage,
                    [](io::ArchiveWriter& archive, const io::Config& config, const std::vector<std::string>&,
                       bool force) { return jobs::run_global_derive_stage(archive, config, force); });
}

}  // namespace mv::cli
