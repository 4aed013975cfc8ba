#include "jobs/ingest/ingest.hpp"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "io/archive/archive_layout.hpp"
#include "io/archive/sha256.hpp"
#include "io/motion/motion_file.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/signals/stop_request.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_capture_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".bvh" || ext == ".amc";
}

std::string iso8601_utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

/// What the parallel phase learns about one input file.
struct Parsed {
  std::string sha256;
  std::optional<Motion> motion;
  /// "file:line: reason" when the file was rejected.
  std::string rejection;
};

struct Location {
  std::string session;
  std::string stream;
};

// `base`, or `base_2`, `base_3`, ... : the first that `taken` says is free.
template <class Taken>
std::string unique_name(const std::string& base, Taken taken) {
  if (!taken(base)) return base;
  for (int suffix = 2;; ++suffix) {
    std::string candidate = base;
    candidate.append("_").append(std::to_string(suffix));
    if (!taken(candidate)) return candidate;
  }
}

Parsed parse_one(const std::string& path, const IngestOptions& options,
                 const std::unordered_map<std::string, Location>& known) {
  Parsed result;
  try {
    if (!fs::is_regular_file(path)) {
      throw io::ParseError(path, 0, fs::exists(path) ? "not a regular file" : "no such file or directory");
    }
    result.sha256 = io::sha256_file(path);
    if (known.contains(result.sha256) && !options.force) return result;  // skipped: no need to parse
    result.motion = io::read_motion_file(path, options.asf_path, options.amc_fps);
  } catch (const io::ParseError& e) {
    result.rejection = e.what();
  } catch (const std::exception& e) {
    result.rejection = path + ": " + e.what();
  }
  return result;
}

}  // namespace

std::string IngestOptions::Validate() const {
  if (inputs.empty()) return "inputs = []; violated: at least one file or directory";
  if (!(amc_fps > 0.0) || !std::isfinite(amc_fps)) {
    return "amc_fps = " + std::to_string(amc_fps) + "; violated: amc_fps > 0";
  }
  if (batch_files < 0) return "batch_files = " + std::to_string(batch_files) + "; violated: batch_files >= 0";
  if (!session.empty() && (session.find('/') != std::string::npos || session == "." || session == "..")) {
    return "session = '" + session + "'; violated: a name without '/' that is not '.' or '..'";
  }
  if (!asf_path.empty() && !fs::is_regular_file(asf_path)) {
    return "asf_path = '" + asf_path + "'; violated: an existing ASF file";
  }
  return "";
}

std::string IngestSummary::BriefReport() const {
  std::string text = std::to_string(added) + " added";
  if (replaced > 0) text += " (" + std::to_string(replaced) + " replaced)";
  text += ", " + std::to_string(skipped) + " skipped (already present), " + std::to_string(rejected) + " rejected";
  return text;
}

std::vector<std::string> expand_inputs(const IngestOptions& options) {
  std::vector<std::string> files;
  for (const std::string& input : options.inputs) {
    std::error_code error;
    if (fs::is_directory(input, error)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(input, fs::directory_options::skip_permission_denied, error);
           !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
        if (it->is_regular_file(error) && is_capture_file(it->path())) found.push_back(it->path().string());
      }
      if (error) spdlog::warn("{}: cannot list everything below it: {}", input, error.message());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (lower_extension(input) == ".asf") {
      spdlog::info("{}: an ASF skeleton, not a stream; the AMC files beside it use it", input);
    } else {
      files.push_back(input);  // missing or unsupported files are rejected when parsed
    }
  }
  if (!options.session.empty()) {
    // One session: its streams in file-name order (ties by full path).
    std::stable_sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
      const std::string name_a = fs::path(a).filename().string(), name_b = fs::path(b).filename().string();
      return name_a != name_b ? name_a < name_b : a < b;
    });
  }
  return files;
}

IngestSummary run_ingest(const IngestOptions& options, io::ArchiveWriter& archive) {
  if (const std::string problem = options.Validate(); !problem.empty()) throw std::invalid_argument(problem);
  const std::vector<std::string> files = expand_inputs(options);
  IngestSummary summary;

  // Content already in the archive, by SHA-256.
  std::unordered_map<std::string, Location> known;
  for (const io::SessionInfo& session : archive.sessions()) {
    for (const io::StreamInfo& stream : session.streams) {
      known.try_emplace(stream.source.source_sha256, Location{session.name, stream.name});
    }
  }
  std::unordered_set<std::string> written_this_run;
  auto note_session = [&summary](const std::string& session) {
    if (std::find(summary.sessions.begin(), summary.sessions.end(), session) == summary.sessions.end()) {
      summary.sessions.push_back(session);
    }
  };
  std::string shared_session;  // the --session target, once created

  const int threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const std::size_t batch =
      static_cast<std::size_t>(options.batch_files > 0 ? options.batch_files : 2 * std::max(1, threads));

  for (std::size_t begin = 0; begin < files.size(); begin += batch) {
    throw_if_stop_requested();  // safe point: sessions before this batch are committed
    const std::size_t end = std::min(files.size(), begin + batch);
    std::vector<Parsed> parsed(end - begin);
    mv::parallel_for(begin, end, [&](std::size_t i) { parsed[i - begin] = parse_one(files[i], options, known); });

    // One thread, input order: the archive's content does not depend on scheduling.
    for (std::size_t i = begin; i < end; ++i) {
      throw_if_stop_requested();  // between files: what is not committed is abandoned
      Parsed& result = parsed[i - begin];
      const std::string& path = files[i];
      if (!result.rejection.empty()) {
        spdlog::error("{}", result.rejection);
        summary.rejections.push_back(result.rejection);
        ++summary.rejected;
        continue;
      }
      const auto present = known.find(result.sha256);
      if (present != known.end() && (!options.force || written_this_run.contains(result.sha256))) {
        spdlog::info("{}: skipped, identical content already in session '{}' stream '{}'", path,
                     present->second.session, present->second.stream);
        note_session(present->second.session);
        ++summary.skipped;
        continue;
      }
      const bool replacing = present != known.end();
      const Motion& motion = *result.motion;
      const io::StreamSource source{.source_path = fs::absolute(path).lexically_normal().string(),
                                    .source_sha256 = result.sha256,
                                    .ingested_at = iso8601_utc_now(),
                                    .tool_version = options.tool_version};
      Location location;
      if (replacing) {
        location = present->second;
        archive.replace_stream(location.session, location.stream, motion, source);
        ++summary.replaced;
      } else {
        const std::string stem = fs::path(path).stem().string();
        if (options.session.empty() || shared_session.empty()) {
          location.session =
              unique_name(options.session.empty() ? stem : options.session,
                          [&](const std::string& name) { return archive.exists(io::layout::session_path(name)); });
          archive.create_session(location.session);
          ++summary.sessions_created;
          if (!options.session.empty()) shared_session = location.session;
        } else {
          location.session = shared_session;
        }
        location.stream = unique_name(stem, [&](const std::string& name) {
          return archive.exists(io::layout::stream_path(location.session, name));
        });
        archive.add_stream(location.session, location.stream, motion, source);
        known.emplace(result.sha256, location);  // invalidates `present`
      }
      written_this_run.insert(result.sha256);
      note_session(location.session);
      ++summary.added;
      summary.frames_added += motion.frame_count();
      spdlog::info("{}: {} session '{}' stream '{}' ({} frames, {} channels, {:g} fps)", path,
                   replacing ? "replaced" : "added as", location.session, location.stream, motion.frame_count(),
                   motion.skeleton.channel_count(), motion.fps());
      result.motion.reset();  // memory: the batch keeps only what is still to be written
      // Without --session every file is a finished session: publish it now.
      if (options.session.empty() && options.commit) archive.commit();
    }
  }
  if (options.commit) archive.commit();  // the --session session (and --force replacements), all at once
  return summary;
}

}  // namespace mv::jobs
