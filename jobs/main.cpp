// motionvocab: the command-line entry point. Parses, sets up logging and the thread
// budget, runs the chosen subcommand and maps failures onto the documented exit codes.

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <memory>

#include "io/archive/archive_error.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/signals/stop_request.hpp"

namespace {

void configure_logging(const mv::cli::GlobalOptions& globals) {
  std::vector<spdlog::sink_ptr> sinks;
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  console->set_level(globals.quiet            ? spdlog::level::warn
                     : globals.verbosity >= 2 ? spdlog::level::trace
                     : globals.verbosity == 1 ? spdlog::level::debug
                                              : spdlog::level::info);
  sinks.push_back(console);
  if (!globals.log_file.empty()) {
    auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(globals.log_file, false);
    file->set_level(spdlog::level::debug);
    sinks.push_back(file);
  }
  auto logger = std::make_shared<spdlog::logger>("motionvocab", sinks.begin(), sinks.end());
  logger->set_level(spdlog::level::trace);
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mv::cli;
  CLI::App app{"motionvocab: motion vocabularies from human motion capture (Jenkins & Mataric)"};
  app.set_version_flag("--version", std::string("motionvocab ") + MV_VERSION);
  app.require_subcommand(1);
  GlobalOptions globals;
  app.add_flag("-v,--verbose", globals.verbosity, "More log output (-vv for trace)");
  app.add_flag("--quiet", globals.quiet, "Only warnings and errors");
  app.add_option("--log-file", globals.log_file, "Also write the log to this file");
  app.fallthrough();

  Action action;
  add_ingest_command(app, globals, action);
  add_inspect_command(app, globals, action);
  add_config_command(app, globals, action);
  add_segment_command(app, globals, action);
  add_derive_command(app, globals, action);
  add_synth_command(app, globals, action);
  add_evaluate_command(app, globals, action);
  add_tune_command(app, globals, action);
  add_isomap_command(app, globals, action);
  add_generate_command(app, globals, action);
  add_evaluate_segments_command(app, globals, action);
  add_report_command(app, globals, action);
  add_run_command(app, globals, action);
  add_classify_command(app, globals, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsageError;
  }

  try {
    configure_logging(globals);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: cannot open log file '{}': {}\n", globals.log_file, e.what());
    return kUsageError;
  }
  const int threads = globals.threads > 0 ? globals.threads : tbb::info::default_concurrency();
  tbb::global_control thread_budget(tbb::global_control::max_allowed_parallelism, threads);
  mv::jobs::install_stop_handlers();  // SIGINT/SIGTERM: stop at the next safe point

  try {
    return action ? action() : kUsageError;
  } catch (const UsageError& e) {
    spdlog::error("{}", e.what());
    return kUsageError;
  } catch (const mv::jobs::StopRequested& e) {
    spdlog::warn("{}", e.what());
    return e.exit_code();
  } catch (const mv::io::ArchiveBusyError& e) {
    spdlog::error("{}; try again when it has finished", e.what());
    return kUsageError;
  } catch (const mv::io::ArchiveError& e) {
    // Disk full, unwritable or damaged archive: the archive stays as last committed.
    spdlog::error("{}", e.what());
    return kInternalError;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return kInternalError;
  }
}
