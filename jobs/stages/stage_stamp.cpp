#include "jobs/stages/stage_stamp.hpp"

#include <algorithm>

#include "io/archive/sha256.hpp"
#include "jobs/stages/usage_error.hpp"

namespace mv::jobs {

io::StageStamp make_stamp(const std::string& params_yaml, const std::vector<std::string>& inputs) {
  std::string joined;
  for (const std::string& input : inputs) joined += input + "\n";
  return {params_yaml, io::sha256_hex(params_yaml), io::sha256_hex(joined)};
}

std::vector<std::string> select_sessions(const io::ArchiveReader& archive, const std::vector<std::string>& requested) {
  const std::vector<std::string> all = archive.session_names();
  if (requested.empty()) return all;
  for (const std::string& name : requested) {
    if (std::find(all.begin(), all.end(), name) == all.end()) {
      throw UsageError("session '" + name + "' is not in " + archive.path() + " (it has " + std::to_string(all.size()) +
                       " sessions; see motionvocab inspect)");
    }
  }
  return requested;
}

}  // namespace mv::jobs
