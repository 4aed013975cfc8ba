#include "io/archive/run_store.hpp"

#include <algorithm>

#include "io/archive/archive_layout.hpp"

namespace mv::io {

namespace {

const ArrayOptions kSmall{.axes = "session", .units = "", .compress = false};

void write_strings_if_any(ArchiveWriter& archive, const std::string& path, const std::vector<std::string>& values,
                          const std::string& axes) {
  if (!values.empty()) archive.write_strings(path, values, axes);
}

std::vector<std::string> strings_or_none(const ArchiveReader& archive, const std::string& path) {
  return archive.exists(path) ? archive.read_strings(path) : std::vector<std::string>{};
}

template <ArchiveAttribute T>
T attribute_or(const ArchiveReader& archive, const std::string& object, const std::string& name, T fallback) {
  return archive.has_attribute(object, name) ? archive.read_attribute<T>(object, name) : fallback;
}

}  // namespace

void write_run_record(ArchiveWriter& archive, const RunRecord& r) {
  const std::string group = layout::run_path(r.run_id);
  if (archive.exists(group)) archive.remove(group);
  archive.create_group(group);
  archive.write_attribute(group, "config", r.config);
  archive.write_attribute(group, "config_hash", r.config_hash);
  archive.write_attribute(group, "config_source", r.config_source);
  archive.write_attribute(group, "tool_version", r.tool_version);
  archive.write_attribute(group, "threads", r.threads);
  archive.write_attribute(group, "ranks", r.ranks);
  archive.write_attribute(group, "host", r.host);
  archive.write_attribute(group, "started", r.started);
  archive.write_attribute(group, "finished", r.finished);
  archive.write_attribute(group, "status", r.status);
  archive.write_attribute(group, "wall_s", r.wall_s);
  archive.write_attribute(group, "report_s", r.report_s);
  write_strings_if_any(archive, group + "/overrides", r.overrides, "override");
  write_strings_if_any(archive, group + "/input_files", r.input_files, "input");
  write_strings_if_any(archive, group + "/input_sha256", r.input_sha256, "input");
  write_strings_if_any(archive, group + "/rejections", r.rejections, "rejection");
  if (r.sessions.empty()) return;

  const std::size_t n = r.sessions.size();
  const std::size_t n_stages = r.sessions.front().stages.size();
  std::vector<std::string> names, stages, status, messages;
  std::vector<std::int64_t> frames;
  std::vector<std::int32_t> counts;
  std::vector<double> seconds;
  for (const RunStage& s : r.sessions.front().stages) stages.push_back(s.stage);
  for (const RunSession& s : r.sessions) {
    names.push_back(s.session);
    frames.push_back(s.frames);
    counts.insert(counts.end(), {s.segments, s.primitives, s.behaviors});
    for (std::size_t k = 0; k < n_stages; ++k) {
      const RunStage& stage = k < s.stages.size() ? s.stages[k] : RunStage{stages[k], "not run", 0.0, ""};
      seconds.push_back(stage.seconds);
      status.push_back(stage.status);
      messages.push_back(stage.message);
    }
  }
  archive.write_strings(group + "/sessions", names, "session");
  archive.write_strings(group + "/stages", stages, "stage");
  archive.write_array<std::int64_t>(group + "/session_frames", {n}, frames, kSmall);
  archive.write_array<std::int32_t>(
      group + "/session_counts", {n, 3}, counts,
      {.axes = "session,count(segments|primitives|behaviors)", .units = "", .compress = false});
  archive.write_array<double>(group + "/stage_seconds", {n, n_stages}, seconds,
                              {.axes = "session,stage", .units = "s", .compress = false});
  // HDF5 string datasets here are 1-D: [session, stage] flattened row-major.
  archive.write_strings(group + "/stage_status", status, "session*stage (row-major)");
  archive.write_strings(group + "/stage_messages", messages, "session*stage (row-major)");
}

std::vector<RunRecord> read_run_records(const ArchiveReader& archive) {
  std::vector<RunRecord> runs;
  const std::string root(layout::kRunsGroup);
  if (!archive.exists(root)) return runs;
  for (const std::string& id : archive.children(root)) {
    const std::string group = layout::run_path(id);
    RunRecord r;
    r.run_id = id;
    r.config = attribute_or<std::string>(archive, group, "config", "");
    r.config_hash = attribute_or<std::string>(archive, group, "config_hash", "");
    r.config_source = attribute_or<std::string>(archive, group, "config_source", "");
    r.tool_version = attribute_or<std::string>(archive, group, "tool_version", "");
    r.threads = attribute_or<std::int64_t>(archive, group, "threads", 0);
    r.ranks = attribute_or<std::int64_t>(archive, group, "ranks", 1);
    r.host = attribute_or<std::string>(archive, group, "host", "");
    r.started = attribute_or<std::string>(archive, group, "started", "");
    r.finished = attribute_or<std::string>(archive, group, "finished", "");
    r.status = attribute_or<std::string>(archive, group, "status", "");
    r.wall_s = attribute_or<double>(archive, group, "wall_s", 0.0);
    r.report_s = attribute_or<double>(archive, group, "report_s", 0.0);
    r.overrides = strings_or_none(archive, group + "/overrides");
    r.input_files = strings_or_none(archive, group + "/input_files");
    r.input_sha256 = strings_or_none(archive, group + "/input_sha256");
    r.rejections = strings_or_none(archive, group + "/rejections");
    const std::vector<std::string> names = strings_or_none(archive, group + "/sessions");
    if (!names.empty()) {
      const std::vector<std::string> stages = archive.read_strings(group + "/stages");
      const std::vector<std::string> status = archive.read_strings(group + "/stage_status");
      const std::vector<std::string> messages = archive.read_strings(group + "/stage_messages");
      const ArrayData<std::int64_t> frames = archive.read_array<std::int64_t>(group + "/session_frames");
      const ArrayData<std::int32_t> counts = archive.read_array<std::int32_t>(group + "/session_counts");
      const ArrayData<double> seconds = archive.read_array<double>(group + "/stage_seconds");
      for (std::size_t i = 0; i < names.size(); ++i) {
        RunSession s;
        s.session = names[i];
        s.frames = frames.values.at(i);
        s.segments = counts.values.at(3 * i);
        s.primitives = counts.values.at(3 * i + 1);
        s.behaviors = counts.values.at(3 * i + 2);
        for (std::size_t k = 0; k < stages.size(); ++k) {
          const std::size_t at = i * stages.size() + k;
          s.stages.push_back({stages[k], status.at(at), seconds.values.at(at), messages.at(at)});
        }
        r.sessions.push_back(std::move(s));
      }
    }
    runs.push_back(std::move(r));
  }
  // Run ids start with the UTC start time: their order is the runs' order.
  std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) { return a.run_id < b.run_id; });
  return runs;
}

}  // namespace mv::io
