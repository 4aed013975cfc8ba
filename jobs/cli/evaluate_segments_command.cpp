// `motionvocab evaluate-segments --archive A.h5 --labels L.csv [--tolerance F | --tolerance-s S] [--json]`:
// boundary precision, recall, matched recall, F1 and chance recall of the stored
// segmentations against labelled ranges, per stream, per session and overall (pooled).
// Exit 2 when a labels row names no stream of the archive or a labelled stream has no
// segmentation; the other streams are still evaluated and reported.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/archive/archive.hpp"
#include "io/labels/labels_csv.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/evaluate_segments.hpp"

namespace mv::cli {

namespace {

using nlohmann::ordered_json;

struct EvaluateArguments {
  std::string archive_path;
  std::string labels_path;
  std::int64_t tolerance_frames = 60;
  /// Set when --tolerance-s is given.
  std::optional<double> tolerance_s;
  double tolerance_s_value = 0.0;
  bool json = false;
};

ordered_json agreement_json(const BoundaryAgreement& a) {
  return {{"detected", a.detected_count},
          {"reference", a.reference_count},
          {"matched", a.matched_count},
          {"reference_hits", a.reference_hits},
          {"precision", a.precision},
          {"recall", a.recall},
          {"matched_recall", a.matched_recall},
          {"f1", a.f1},
          {"chance_recall", a.chance_recall},
          {"covered_frames", a.covered_frames},
          {"frames", a.frame_count}};
}

ordered_json to_json(const jobs::SegmentEvaluation& evaluation, const EvaluateArguments& arguments) {
  ordered_json streams = ordered_json::array();
  for (const jobs::StreamEvaluation& s : evaluation.streams) {
    ordered_json entry = {{"session", s.session},
                          {"stream", s.stream},
                          {"fps", s.fps},
                          {"tolerance_frames", s.tolerance_frames},
                          {"first_motion_frame", s.first_motion_frame},
                          {"n_frames", s.n_frames},
                          {"detected_boundaries", s.detected},
                          {"reference_boundaries", s.reference}};
    entry.update(agreement_json(s.agreement));
    streams.push_back(std::move(entry));
  }
  ordered_json sessions = ordered_json::array();
  for (const jobs::SessionBoundaryEvaluation& s : evaluation.sessions) {
    ordered_json entry = {{"session", s.session}};
    entry.update(agreement_json(s.agreement));
    sessions.push_back(std::move(entry));
  }
  ordered_json tolerance = arguments.tolerance_s ? ordered_json{{"seconds", *arguments.tolerance_s}}
                                                 : ordered_json{{"frames", arguments.tolerance_frames}};
  return {{"archive", arguments.archive_path},
          {"labels", arguments.labels_path},
          {"tolerance", tolerance},
          {"streams", streams},
          {"sessions", sessions},
          {"overall", agreement_json(evaluation.overall)},
          {"unknown_labels", evaluation.unknown_keys},
          {"unsegmented", evaluation.unsegmented}};
}

std::vector<std::string> table_row(std::string scope, std::string tolerance, const BoundaryAgreement& a) {
  return {std::move(scope),
          std::move(tolerance),
          std::to_string(a.detected_count),
          std::to_string(a.reference_count),
          std::to_string(a.reference_hits),
          std::to_string(a.matched_count),
          fmt::format("{:.3f}", a.precision),
          fmt::format("{:.3f}", a.recall),
          fmt::format("{:.3f}", a.matched_recall),
          fmt::format("{:.3f}", a.f1),
          fmt::format("{:.3f}", a.chance_recall)};
}

std::string format_text(const jobs::SegmentEvaluation& evaluation) {
  std::vector<std::vector<std::string>> rows = {{"scope", "tol_frames", "detected", "reference", "hits", "matched",
                                                 "precision", "recall", "matched_recall", "f1", "chance_recall"}};
  for (const jobs::StreamEvaluation& s : evaluation.streams) {
    rows.push_back(table_row(s.session + "/" + s.stream, std::to_string(s.tolerance_frames), s.agreement));
  }
  for (const jobs::SessionBoundaryEvaluation& s : evaluation.sessions) {
    rows.push_back(table_row("session " + s.session, "", s.agreement));
  }
  rows.push_back(table_row("overall", "", evaluation.overall));
  std::vector<std::size_t> widths(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string text;
  for (const auto& row : rows) {
    std::string line = fmt::format("{:<{}}", row[0], widths[0]);
    for (std::size_t c = 1; c < row.size(); ++c) line += fmt::format("  {:>{}}", row[c], widths[c]);
    text += line + "\n";
  }
  for (const std::string& key : evaluation.unknown_keys) text += "unknown labels: " + key + "\n";
  for (const std::string& stream : evaluation.unsegmented) text += "not segmented: " + stream + "\n";
  return text;
}

int run_evaluate_segments(const EvaluateArguments& arguments) {
  if (!std::filesystem::exists(arguments.archive_path)) {
    throw UsageError("archive '" + arguments.archive_path + "' does not exist");
  }
  if (!std::filesystem::exists(arguments.labels_path)) {
    throw UsageError("labels file '" + arguments.labels_path + "' does not exist");
  }
  jobs::EvaluateSegmentsOptions options;
  options.tolerance_frames = arguments.tolerance_frames;
  options.tolerance_s = arguments.tolerance_s;
  if (const std::string why = options.Validate(); !why.empty()) throw UsageError(why);

  jobs::SegmentEvaluation evaluation;
  try {
    const io::LabelsFile labels = io::read_labels_csv(arguments.labels_path);
    const io::ArchiveReader archive(arguments.archive_path);
    evaluation = jobs::evaluate_segments(archive, labels, options);
  } catch (const io::ParseError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  } catch (const io::ArchiveError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  }
  for (const std::string& key : evaluation.unknown_keys) spdlog::error("labels name no stream of the archive: {}", key);
  for (const std::string& stream : evaluation.unsegmented) {
    spdlog::error("labelled stream {} has no segmentation (run `motionvocab segment` first)", stream);
  }
  const std::string output = arguments.json ? to_json(evaluation, arguments).dump(2) + "\n" : format_text(evaluation);
  std::fwrite(output.data(), 1, output.size(), stdout);
  std::fflush(stdout);
  return evaluation.unknown_keys.empty() && evaluation.unsegmented.empty() ? kOk : kInputRejected;
}

}  // namespace

void add_evaluate_segments_command(CLI::App& app, GlobalOptions& /*globals*/, Action& action) {
  auto arguments = std::make_shared<EvaluateArguments>();
  CLI::App* command = app.add_subcommand(
      "evaluate-segments", "Boundary precision, recall and F1 of the stored segmentations against labelled ranges");
  command->add_option("--archive", arguments->archive_path, "Archive (HDF5)")->required();
  command->add_option("--labels", arguments->labels_path, "Labels CSV: session,start_frame,end_frame[,label]")
      ->required();
  CLI::Option* frames =
      command->add_option("--tolerance", arguments->tolerance_frames, "Tolerance in frames (default 60)");
  CLI::Option* seconds = command
                             ->add_option("--tolerance-s", arguments->tolerance_s_value,
                                          "Tolerance in seconds (converted with each stream's fps)")
                             ->excludes(frames);
  command->add_flag("--json", arguments->json, "Machine-readable output (JSON) instead of a table");
  command->callback([&action, arguments, seconds] {
    if (seconds->count() > 0) arguments->tolerance_s = arguments->tolerance_s_value;
    action = [arguments] { return run_evaluate_segments(*arguments); };
  });
}

}  // namespace mv::cli
