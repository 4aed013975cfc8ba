// `motionvocab inspect A.h5 [--json] [--verify]`: what an archive holds and which stages have
// run; --verify reads every dataset in full instead (io/archive/archive_verify.hpp).
// Stage progress is read from the presence of the objects each stage writes
// (io/archive/archive_layout.hpp), so later stages show up here without changes.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/archive_verify.hpp"
#include "io/archive/segmentation_store.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/global_derive_stage.hpp"

namespace mv::cli {

namespace {

using nlohmann::ordered_json;

struct InspectArguments {
  std::string archive_path;
  bool json = false;
  bool verify = false;
};

// Segment count and length distribution (seconds) of a segmented stream; null otherwise.
ordered_json segment_lengths(const io::ArchiveReader& archive, const io::StreamInfo& stream) {
  if (!io::has_stream_segmentation(archive, stream.session, stream.name)) return nullptr;
  std::vector<int> lengths;
  for (const Segment& s : io::read_stream_segmentation(archive, stream.session, stream.name).stream.segments) {
    lengths.push_back(s.length());
  }
  if (lengths.empty()) return {{"count", 0}};
  std::sort(lengths.begin(), lengths.end());
  const std::size_t m = lengths.size() / 2;
  const double median = lengths.size() % 2 ? lengths[m] : 0.5 * (lengths[m - 1] + lengths[m]);
  return {{"count", lengths.size()},
          {"min_s", lengths.front() * stream.frame_time_s},
          {"median_s", median * stream.frame_time_s},
          {"max_s", lengths.back() * stream.frame_time_s}};
}

// The global vocabulary (derive --global), from its attributes: null when there is none.
ordered_json describe_global(const io::ArchiveReader& archive) {
  const std::string root = io::layout::vocab_path(jobs::kGlobalVocabulary);
  if (!archive.exists(root)) return nullptr;
  const auto text = [&](const char* name) {
    return archive.has_attribute(root, name) ? archive.read_attribute<std::string>(root, name) : std::string();
  };
  return {
      {"sessions", archive.exists(root + "/session_names") ? archive.read_strings(root + "/session_names").size() : 0},
      {"primitives", archive.read_attribute<std::int64_t>(root, "primitive_count")},
      {"behaviors", archive.read_attribute<std::int64_t>(root, "behavior_count")},
      {"primitive_method", text("primitive_method")},
      {"behavior_method", text("behavior_method")},
      {"primitive_update", text("primitive_update")}};
}

ordered_json describe(const io::ArchiveReader& archive) {
  ordered_json sessions = ordered_json::array();
  std::int64_t total_frames = 0;
  std::size_t total_streams = 0;
  for (const io::SessionInfo& session : archive.sessions()) {
    ordered_json streams = ordered_json::array();
    for (const io::StreamInfo& stream : session.streams) {
      ordered_json stages = ordered_json::object();
      for (const auto& [stage, object] : io::layout::kStreamStageObjects) {
        stages[std::string(stage)] = archive.exists(stream.object_path() + "/" + std::string(object));
      }
      streams.push_back({{"name", stream.name},
                         {"order", stream.order},
                         {"frames", stream.n_frames},
                         {"duration_s", static_cast<double>(stream.n_frames) * stream.frame_time_s},
                         {"fps", 1.0 / stream.frame_time_s},
                         {"frame_time_s", stream.frame_time_s},
                         {"channels", stream.n_channels},
                         {"source_path", stream.source.source_path},
                         {"source_sha256", stream.source.source_sha256},
                         {"ingested_at", stream.source.ingested_at},
                         {"tool_version", stream.source.tool_version},
                         {"stages", stages},
                         {"segments", segment_lengths(archive, stream)}});
      total_frames += stream.n_frames;
      ++total_streams;
    }
    const std::string vocab = io::layout::vocab_path(session.name);
    ordered_json stages = {{"vocab", archive.exists(vocab)}};
    for (const auto& [stage, object] : io::layout::kVocabStageObjects) {
      stages[std::string(stage)] = archive.exists(vocab + "/" + std::string(object));
    }
    sessions.push_back({{"name", session.name},
                        {"notes", session.notes},
                        {"n_streams", session.streams.size()},
                        {"stages", stages},
                        {"streams", streams}});
  }
  const std::string runs_group(io::layout::kRunsGroup);
  return {{"archive", archive.path()},
          {"format", std::string(io::layout::kFormatName)},
          {"format_version", archive.format_version()},
          {"created_by", archive.created_by()},
          {"totals", {{"sessions", sessions.size()}, {"streams", total_streams}, {"frames", total_frames}}},
          {"sessions", sessions},
          {"global_vocabulary", describe_global(archive)},
          {"runs", archive.exists(runs_group) ? archive.children(runs_group) : std::vector<std::string>{}}};
}

// Columns padded to their widest cell; the last column is left ragged.
std::string format_table(const std::vector<std::vector<std::string>>& rows, const std::vector<bool>& right_aligned) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()));
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string text;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) line += "  ";
      const bool last = c + 1 == row.size();
      if (c < right_aligned.size() && right_aligned[c]) {
        line += fmt::format("{:>{}}", row[c], widths[c]);
      } else {
        line += last ? row[c] : fmt::format("{:<{}}", row[c], widths[c]);
      }
    }
    text += line + "\n";
  }
  return text;
}

std::string yes_no(bool value) { return value ? "yes" : "-"; }

std::string format_text(const ordered_json& model) {
  const auto& totals = model["totals"];
  std::string text = fmt::format("archive {} ({} v{}, created by {})\n", model["archive"].get<std::string>(),
                                 model["format"].get<std::string>(), model["format_version"].get<long>(),
                                 model["created_by"].get<std::string>());
  text += fmt::format("{} sessions, {} streams, {} frames\n", totals["sessions"].get<std::size_t>(),
                      totals["streams"].get<std::size_t>(), totals["frames"].get<std::int64_t>());
  if (model["sessions"].empty()) return text;

  std::vector<std::vector<std::string>> streams = {{"session", "stream", "frames", "duration_s", "fps", "channels"}};
  for (const auto& [stage, object] : io::layout::kStreamStageObjects) streams[0].emplace_back(stage);
  streams[0].emplace_back("segments");
  streams[0].emplace_back("seg_s min/med/max");
  streams[0].emplace_back("source");
  std::vector<std::vector<std::string>> stages = {{"session", "streams", "vocab"}};
  for (const auto& [stage, object] : io::layout::kVocabStageObjects) stages[0].emplace_back(stage);

  for (const auto& session : model["sessions"]) {
    const std::string name = session["name"].get<std::string>();
    for (const auto& stream : session["streams"]) {
      std::vector<std::string> row = {name,
                                      stream["name"].get<std::string>(),
                                      std::to_string(stream["frames"].get<std::int64_t>()),
                                      fmt::format("{:.2f}", stream["duration_s"].get<double>()),
                                      fmt::format("{:.1f}", stream["fps"].get<double>()),
                                      std::to_string(stream["channels"].get<int>())};
      for (const auto& [stage, object] : io::layout::kStreamStageObjects) {
        row.push_back(yes_no(stream["stages"][std::string(stage)].get<bool>()));
      }
      const auto& segments = stream["segments"];
      row.push_back(segments.is_null() ? "-" : std::to_string(segments["count"].get<std::size_t>()));
      row.push_back(segments.is_null() || !segments.contains("min_s")
                        ? "-"
                        : fmt::format("{:.2f}/{:.2f}/{:.2f}", segments["min_s"].get<double>(),
                                      segments["median_s"].get<double>(), segments["max_s"].get<double>()));
      row.push_back(stream["source_path"].get<std::string>());
      streams.push_back(std::move(row));
    }
    std::vector<std::string> row = {name, std::to_string(session["n_streams"].get<std::size_t>()),
                                    yes_no(session["stages"]["vocab"].get<bool>())};
    for (const auto& [stage, object] : io::layout::kVocabStageObjects) {
      row.push_back(yes_no(session["stages"][std::string(stage)].get<bool>()));
    }
    stages.push_back(std::move(row));
  }
  std::vector<bool> stream_right = {false, false, true, true, true, true};
  text += "\n" + format_table(streams, stream_right);
  text += "\n" + format_table(stages, {false, true});
  if (const auto& global = model["global_vocabulary"]; !global.is_null()) {
    const std::string update = global["primitive_update"].get<std::string>();
    text +=
        fmt::format("\nglobal vocabulary: {} primitives, {} behaviors over {} sessions (methods {} / {}{})\n",
                    global["primitives"].get<std::int64_t>(), global["behaviors"].get<std::int64_t>(),
                    global["sessions"].get<std::size_t>(), global["primitive_method"].get<std::string>(),
                    global["behavior_method"].get<std::string>(), update.empty() ? "" : "; primitive pass " + update);
  }
  const auto& runs = model["runs"];
  text += runs.empty() ? std::string("\nruns: none\n") : fmt::format("\nruns: {}\n", runs.size());
  return text;
}

// --verify: every dataset read in full; each damaged one named; exit 2 when any is.
int run_verify(const InspectArguments& arguments) {
  io::ArchiveVerification result;
  try {
    result = io::verify_archive(arguments.archive_path);
  } catch (const io::ArchiveError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  }
  if (arguments.json) {
    ordered_json damaged = ordered_json::array();
    for (const io::DamagedObject& d : result.damaged) damaged.push_back({{"path", d.path}, {"error", d.error}});
    const ordered_json model = {{"archive", arguments.archive_path},
                                {"datasets_ok", result.datasets_ok},
                                {"bytes_read", result.bytes_read},
                                {"damaged", damaged}};
    const std::string output = model.dump(2) + "\n";
    std::fwrite(output.data(), 1, output.size(), stdout);
  } else {
    for (const io::DamagedObject& d : result.damaged) {
      fmt::print(stdout, "damaged: {}:{}: {}\n", arguments.archive_path, d.path, d.error);
    }
    fmt::print(stdout, "{}: {} datasets read in full ({:.1f} MB), {} damaged\n", arguments.archive_path,
               result.datasets_ok, static_cast<double>(result.bytes_read) / 1e6, result.damaged.size());
  }
  std::fflush(stdout);
  return result.damaged.empty() ? kOk : kInputRejected;
}

int run_inspect_command(const InspectArguments& arguments) {
  if (!std::filesystem::exists(arguments.archive_path)) {
    throw UsageError("archive '" + arguments.archive_path + "' does not exist");
  }
  if (arguments.verify) return run_verify(arguments);
  std::unique_ptr<io::ArchiveReader> archive;
  ordered_json model;
  try {
    archive = std::make_unique<io::ArchiveReader>(arguments.archive_path);
    model = describe(*archive);
  } catch (const io::ArchiveError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  }
  const std::string output = arguments.json ? model.dump(2) + "\n" : format_text(model);
  std::fwrite(output.data(), 1, output.size(), stdout);
  std::fflush(stdout);
  return kOk;
}

}  // namespace

void add_inspect_command(CLI::App& app, GlobalOptions& /*globals*/, Action& action) {
  auto arguments = std::make_shared<InspectArguments>();
  CLI::App* command =
      app.add_subcommand("inspect", "Show the sessions and streams of an archive and which stages have run");
  command->add_option("archive", arguments->archive_path, "Archive file (HDF5)")->required();
  command->add_flag("--json", arguments->json, "Machine-readable output (JSON) instead of tables");
  command->add_flag("--verify", arguments->verify,
                    "Read every dataset in full (checksums checked), name each damaged one; exit 2 if any");
  command->callback([&action, arguments] { action = [arguments] { return run_inspect_command(*arguments); }; });
}

}  // namespace mv::cli
