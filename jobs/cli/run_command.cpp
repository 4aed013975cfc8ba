// `motionvocab run CONFIG.yaml`: the whole pipeline for every session the config names
// (jobs/pipeline/pipeline.hpp), then a table per session on stdout.

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <memory>
#include <optional>

#include "jobs/cli/commands.hpp"
#include "jobs/pipeline/distributed.hpp"
#include "jobs/pipeline/pipeline.hpp"
#include "jobs/report/report_stage.hpp"
#include "jobs/signals/stop_request.hpp"

namespace mv::cli {

namespace {

struct RunArguments {
  ConfigOptions config;
  std::vector<std::string> inputs;
  std::string output;
  bool force = false;
  bool no_report = false;
  std::string progress = "auto";
  double progress_interval_s = 10.0;
  double commit_interval_s = 5.0;
};

jobs::ProgressOptions::Mode progress_mode(const std::string& name, bool quiet) {
  if (quiet) return jobs::ProgressOptions::Mode::quiet;
  if (name == "terminal") return jobs::ProgressOptions::Mode::terminal;
  if (name == "lines") return jobs::ProgressOptions::Mode::lines;
  if (name == "none") return jobs::ProgressOptions::Mode::quiet;
  return jobs::ProgressOptions::Mode::automatic;
}

int run_command(const RunArguments& arguments, const GlobalOptions& globals) {
  io::Config config = load_command_config(arguments.config);
  if (!arguments.inputs.empty()) config.ingest.inputs = arguments.inputs;
  if (!arguments.output.empty()) config.output = arguments.output;
  // The config's thread count applies when --threads is not given.
  std::optional<tbb::global_control> threads;
  if (globals.threads == 0 && config.threads > 0) {
    threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(config.threads));
  }

  jobs::PipelineOptions options;
  options.force = arguments.force;
  options.commit_interval_s = arguments.commit_interval_s;
  options.progress = {progress_mode(arguments.progress, globals.quiet), arguments.progress_interval_s};
  options.config_source = arguments.config.path;
  options.overrides = arguments.config.overrides;
  for (const std::string& input : arguments.inputs) options.overrides.push_back("--input " + input);
  if (!arguments.output.empty()) options.overrides.push_back("--output " + arguments.output);
  options.tool_version = std::string("motionvocab ") + MV_VERSION;
  options.stop_requested = [] { return jobs::stop_requested(); };
  if (!arguments.no_report) {
    options.report = [&config, &options](const std::string& archive_path, const std::string&) -> std::string {
      try {
        const io::ArchiveReader archive(archive_path);
        jobs::ReportOptions report;
        report.synth_dir = jobs::run_synth_directory(config);
        report.profiles = config.segment.profiles;
        report.tool_version = options.tool_version;
        const jobs::ReportSummary summary = jobs::write_report(archive, jobs::run_report_directory(config), report);
        spdlog::info("report: {}", summary.index_html);
        return {};
      } catch (const std::exception& e) {
        return e.what();
      }
    };
  }

  jobs::PipelineResult result;
  bool is_root = true;
  try {
    result = jobs::launched_as_mpi_job() ? jobs::run_pipeline_distributed(config, options, is_root)
                                         : jobs::run_pipeline(config, options);
  } catch (const io::ArchiveBusyError& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (is_root) {
    fmt::print("{}", jobs::session_table(result.record));
    fmt::print("archive {}, synthesised motion under {}\n", result.archive_path, jobs::run_synth_directory(config));
    for (const std::string& r : result.record.rejections) spdlog::error("rejected: {}", r);
  }
  if (!result.report_error.empty()) spdlog::error("report: {}", result.report_error);
  // Finished work is committed; main() maps the stop to 128 + signal.
  if (result.stopped) jobs::throw_if_stop_requested();
  return result.inputs_rejected > 0 || result.sessions_failed > 0 || !result.report_error.empty() ? kInputRejected
                                                                                                  : kOk;
}

}  // namespace

void add_run_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  auto arguments = std::make_shared<RunArguments>();
  CLI::App* command = app.add_subcommand(
      "run", "Run ingest, segment, derive, synth and report for every session of a config (resumable)");
  command->add_option("config", arguments->config.path, "Experiment config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--input", arguments->inputs,
                      "Replace the config's ingest.inputs: files or directories (repeatable)");
  command->add_option("--output", arguments->output, "Replace the config's output directory");
  command->add_option("--set", arguments->config.overrides, "Override a config key: key.path=value (repeatable)");
  command->add_flag("--force", arguments->force, "Recompute segment, derive and synth even when up to date");
  command->add_flag("--no-report", arguments->no_report, "Skip the report stage (<output>/report/)");
  command
      ->add_option("--progress", arguments->progress,
                   "Progress display: auto (terminal line or log lines), terminal, lines, none")
      ->check(CLI::IsMember({"auto", "terminal", "lines", "none"}))
      ->capture_default_str();
  command->add_option("--progress-interval", arguments->progress_interval_s, "Seconds between progress log lines")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--commit-interval", arguments->commit_interval_s,
                   "Seconds between commits of finished work (a kill loses at most this much)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_threads_option(*command, globals);
  command->callback(
      [&action, &globals, arguments] { action = [arguments, &globals] { return run_command(*arguments, globals); }; });
}

}  // namespace mv::cli
