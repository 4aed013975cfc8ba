#include "jobs/report/three_bundle.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace mv::jobs {

namespace fs = std::filesystem;

ThreeBundle find_three_bundle(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (fs::is_regular_file(explicit_path)) return {explicit_path, ""};
    return {"", "the three.js bundle " + explicit_path + " does not exist."};
  }
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MOTIONVOCAB_THREE_BUNDLE"); env != nullptr && *env != '\0')
    candidates.emplace_back(env);
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    candidates.push_back(exe.parent_path() / "share" / "motionvocab" / "three-player.js");
    candidates.push_back(exe.parent_path() / ".." / "share" / "motionvocab" / "three-player.js");
  }
  std::string looked;
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c)) return {c.lexically_normal().string(), ""};
    looked += (looked.empty() ? "" : ", ") + c.lexically_normal().string();
  }
  return {"", "three-player.js was not found (looked in " + looked +
                  "); it is built from web/ when esbuild and web/node_modules are installed (scripts/setup.sh)."};
}

}  // namespace mv::jobs
