// `motionvocab report`: a static HTML/SVG report of an archive, with a 3D player, that
// opens from the file system.

#include <spdlog/spdlog.h>

#include <filesystem>

#include "io/archive/archive.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/report/report_stage.hpp"

namespace mv::cli {

void add_report_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    std::string output;
    ConfigOptions config;
    jobs::ReportOptions report;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command =
      app.add_subcommand("report", "Write a static HTML report (plots, 3D player, report.json) of an archive");
  command->add_option("--archive", o->archive, "Archive (HDF5)")->required()->check(CLI::ExistingFile);
  command->add_option("-o,--output", o->output, "Directory to write (index.html, one page per session, report.json)")
      ->required();
  command
      ->add_option("--synth", o->report.synth_dir,
                   "Synthesised motion to include in the player: DIR/<session>/*.bvh (default: <archive dir>/synth)")
      ->check(CLI::ExistingDirectory);
  command->add_option("--three", o->report.three_bundle,
                      "three.js bundle for the player (default: found beside the binary)");
  command->add_option("--path-samples", o->report.max_path_samples, "Interpolated samples drawn per primitive")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--player-samples", o->report.player_samples, "Samples per primitive the player offers")
      ->check(CLI::NonNegativeNumber);
  add_config_options(*command, o->config);
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      const io::Config config = load_command_config(o->config);
      o->report.profiles = config.segment.profiles;
      o->report.tool_version = std::string("motionvocab ") + MV_VERSION;
      const io::ArchiveReader archive(o->archive);
      const jobs::ReportSummary summary = jobs::write_report(archive, o->output, o->report);
      for (const std::string& note : summary.notes) spdlog::info("report: {}", note);
      if (!summary.player) spdlog::warn("report written without the 3D player (see the index page)");
      spdlog::info("report: {} sessions -> {}", summary.sessions, summary.index_html);
      return kOk;
    };
  });
}

}  // namespace mv::cli
