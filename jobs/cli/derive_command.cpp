// `motionvocab derive`: primitive motion modules, meta-level behaviors and transitions of
// the chosen sessions, written under /vocab/<session>.

#include <spdlog/spdlog.h>

#include "io/archive/archive.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/derive_stage.hpp"

namespace mv::cli {

void add_derive_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    std::vector<std::string> sessions;
    bool force = false;
    ConfigOptions config;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("derive", "Derive primitives, behaviors and transitions from segmented sessions");
  command->add_option("--archive", o->archive, "Archive (HDF5)")->required();
  command->add_option("--session", o->sessions, "Only these sessions (repeatable; default all)");
  command->add_flag("--force", o->force, "Recompute even when the stored vocabulary is up to date");
  add_config_options(*command, o->config);
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      const io::Config config = load_command_config(o->config);
      io::ArchiveWriter archive(o->archive, std::string("motionvocab ") + MV_VERSION);
      const jobs::StageSummary summary = jobs::run_derive_stage(archive, config, o->sessions, o->force);
      spdlog::info("derive: {}", summary.BriefReport("derived"));
      return summary.failed > 0 ? kInputRejected : kOk;
    };
  });
}

}  // namespace mv::cli
