#pragma once
// A fresh, empty scratch directory for a test: MV_TEST_TMP_DIR/<suite>/<name>, removed first.

#include <filesystem>
#include <string>

namespace mv::test {

inline std::filesystem::path fresh_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(MV_TEST_TMP_DIR) / suite / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mv::test
