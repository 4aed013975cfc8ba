#pragma once
// Running the real motionvocab binary (MV_BINARY) from integration tests: stdout and
// stderr go to files, the exit code (or -signal) comes back.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace mv::test {

inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// Starts the binary with `args`, stdout and stderr going to the given files.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& out,
                   const std::filesystem::path& err) {
  std::vector<std::string> argv_strings = {MV_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_strings) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(status, 0) << "cannot start " << MV_BINARY;
  return pid;
}

/// Exit code, or -signal when killed.
inline int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

struct RunResult {
  int code;
  std::string out;
  std::string err;
};

/// Runs the binary to completion. Output files are named by this process and a counter,
/// so that tests running in parallel (ctest -j) do not share them.
inline RunResult run(const std::vector<std::string>& args) {
  static std::atomic<int> counter{0};
  const std::filesystem::path dir = std::filesystem::path(MV_TEST_TMP_DIR) / "run";
  std::filesystem::create_directories(dir);
  const std::string stem = std::to_string(getpid()) + "-" + std::to_string(counter++);
  const std::filesystem::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
  const int code = wait_for(spawn(args, out, err));
  RunResult result{code, file_bytes(out), file_bytes(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace mv::test
