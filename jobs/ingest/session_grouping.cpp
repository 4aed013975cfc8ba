#include "jobs/ingest/session_grouping.hpp"

#include <filesystem>
#include <map>
#include <regex>

#include "jobs/ingest/ingest.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;

namespace {

/// The session a file belongs to under the grouping rule; empty when the rule rejects it.
std::string session_of(const std::string& file, const io::IngestConfig& config, const std::regex* pattern) {
  switch (config.grouping) {
    case io::SessionGrouping::per_file:
      return {};
    case io::SessionGrouping::per_directory: {
      const fs::path parent = fs::absolute(file).lexically_normal().parent_path();
      return parent.filename().empty() ? std::string("root") : parent.filename().string();
    }
    case io::SessionGrouping::per_pattern: {
      std::smatch match;
      const std::string stem = fs::path(file).stem().string();
      if (!std::regex_search(stem, match, *pattern) || match.size() < 2 || match[1].length() == 0) return {};
      return match[1].str();
    }
  }
  return {};
}

}  // namespace

GroupedInputs group_inputs(const io::IngestConfig& config) {
  std::regex pattern;
  if (config.grouping == io::SessionGrouping::per_pattern) {
    try {
      pattern = std::regex(config.session_pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("ingest.session_pattern: expected an ECMAScript regex, found '" +
                                  config.session_pattern + "' (" + e.what() + ")");
    }
    if (pattern.mark_count() < 1) {
      throw std::invalid_argument(
          "ingest.session_pattern: expected a regex with a capture group naming the session, found '" +
          config.session_pattern + "'");
    }
  }
  IngestOptions expand;
  expand.inputs = config.inputs;
  GroupedInputs grouped;
  std::map<std::string, std::size_t> index_of;
  for (const std::string& file : expand_inputs(expand)) {
    if (config.grouping == io::SessionGrouping::per_file) {
      grouped.sessions.push_back({{}, {file}});
      continue;
    }
    const std::string session = session_of(file, config, &pattern);
    if (session.empty()) {
      grouped.rejections.push_back(file + ": the file stem does not match ingest.session_pattern '" +
                                   config.session_pattern + "' (its first group names the session)");
      continue;
    }
    const auto [it, added] = index_of.try_emplace(session, grouped.sessions.size());
    if (added) grouped.sessions.push_back({session, {}});
    grouped.sessions[it->second].files.push_back(file);
  }
  return grouped;
}

}  // namespace mv::jobs
