// `motionvocab ingest`: capture files into the archive (jobs/ingest/ingest.hpp).

#include <spdlog/spdlog.h>

#include <memory>

#include "io/archive/archive.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/ingest/session_grouping.hpp"

namespace mv::cli {

namespace {

struct IngestArguments {
  std::string archive_path;
  jobs::IngestOptions options;
  std::string grouping = "per_file";
  std::string session_pattern;
};

// The files grouped into sessions as `run` groups them (ingest.grouping), each group one
// session: per_directory makes a folder of streams (`generate`'s) one session of its name.
std::vector<jobs::SessionInputs> grouped_sessions(const IngestArguments& arguments) {
  io::IngestConfig config;
  config.inputs = arguments.options.inputs;
  config.asf = arguments.options.asf_path;
  config.session_pattern = arguments.session_pattern;
  config.grouping =
      arguments.grouping == "per_directory" ? io::SessionGrouping::per_directory : io::SessionGrouping::per_pattern;
  try {
    jobs::GroupedInputs grouped = jobs::group_inputs(config);
    for (const std::string& rejection : grouped.rejections) spdlog::warn("ingest: {}", rejection);
    return grouped.sessions;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

int run_ingest_command(IngestArguments& arguments) {
  jobs::IngestOptions& options = arguments.options;
  options.tool_version = std::string("motionvocab ") + MV_VERSION;
  if (const std::string problem = options.Validate(); !problem.empty()) throw UsageError(problem);
  if (jobs::expand_inputs(options).empty()) {
    throw UsageError("no .bvh or .amc files among the given paths");
  }
  std::unique_ptr<io::ArchiveWriter> archive;
  try {
    archive = std::make_unique<io::ArchiveWriter>(arguments.archive_path, options.tool_version);
  } catch (const io::ArchiveError& e) {
    throw UsageError(e.what());  // busy, or not an archive: nothing was touched
  }
  if (arguments.grouping == "per_file") {
    const jobs::IngestSummary summary = jobs::run_ingest(options, *archive);
    spdlog::info("ingest: {}", summary.BriefReport());
    return summary.rejected > 0 ? kInputRejected : kOk;
  }
  int rejected = 0;
  for (const jobs::SessionInputs& group : grouped_sessions(arguments)) {
    jobs::IngestOptions one = options;
    one.inputs = group.files;
    one.session = group.session;
    const jobs::IngestSummary summary = jobs::run_ingest(one, *archive);
    spdlog::info("ingest: {}: {}", group.session, summary.BriefReport());
    rejected += summary.rejected;
  }
  return rejected > 0 ? kInputRejected : kOk;
}

}  // namespace

void add_ingest_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  auto arguments = std::make_shared<IngestArguments>();
  CLI::App* command =
      app.add_subcommand("ingest", "Add BVH and ASF/AMC capture files to an archive, one stream per file");
  command->add_option("--archive", arguments->archive_path, "Archive file (HDF5); created when missing")->required();
  command->add_option("--session", arguments->options.session,
                      "Make all files streams of one new session of this name (file-name order); "
                      "default: each file is its own session named by its stem");
  command
      ->add_option("--grouping", arguments->grouping,
                   "Sessions: per_file (each file by its stem), per_directory (a folder of streams, as generate "
                   "writes them, is one session named by the folder) or per_pattern (--session-pattern)")
      ->check(CLI::IsMember({"per_file", "per_directory", "per_pattern"}))
      ->excludes("--session")
      ->capture_default_str();
  command->add_option("--session-pattern", arguments->session_pattern,
                      "With --grouping per_pattern: regex on file stems whose group 1 names the session");
  command->add_option("--asf", arguments->options.asf_path,
                      "ASF skeleton for the AMC files (default: the single .asf beside each)");
  command->add_option("--fps", arguments->options.amc_fps, "Frame rate recorded for AMC files")->capture_default_str();
  command->add_flag("--force", arguments->options.force,
                    "Re-ingest files whose content is already in the archive (rewrite in place)");
  add_threads_option(*command, globals);
  command
      ->add_option("paths", arguments->options.inputs,
                   "Capture files, or directories (every *.bvh and *.amc below them)")
      ->required();
  command->callback([&action, arguments] { action = [arguments] { return run_ingest_command(*arguments); }; });
}

}  // namespace mv::cli
