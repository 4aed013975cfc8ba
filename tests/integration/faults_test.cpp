// Fault injection on the real binary: a full disk (RLIMIT_FSIZE in the child, as
// `ulimit -f` does) during ingest and during derive, damaged chunks found by
// `inspect --verify`, two writers at once, and SIGTERM in the middle of an ingest. After
// every fault the archive must be the last committed one (byte-identical where nothing was
// committed), verify clean, and a plain rerun must complete the work.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "io/archive/archive.hpp"
#include "run_binary.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using test::file_bytes;
using test::run;
using test::RunResult;

const fs::path kSample = MV_SAMPLE_DATA_DIR;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("faults", name); }

// Runs the binary with every file it writes limited to `max_bytes` (a full disk from the
// process's point of view: writes past the limit fail with EFBIG). Output goes to pipes'
// stand-ins in `dir`, opened before the limit applies.
RunResult run_with_file_limit(const std::vector<std::string>& args, std::uintmax_t max_bytes, const fs::path& dir) {
  const fs::path out = dir / "limited.out", err = dir / "limited.err";
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    const rlimit limit{max_bytes, max_bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    std::vector<std::string> argv_strings = {MV_BINARY};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_strings) argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const int code = test::wait_for(pid);
  return {code, file_bytes(out), file_bytes(err)};
}

std::vector<std::string> session_names(const fs::path& archive) {
  return io::ArchiveReader(archive.string()).session_names();
}

void expect_verifies(const fs::path& archive) {
  const RunResult verify = run({"inspect", archive.string(), "--verify"});
  EXPECT_EQ(verify.code, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find(", 0 damaged"), std::string::npos) << verify.out;
}

TEST(Faults, DiskFullDuringIngestKeepsTheArchiveAndARerunCompletes) {
  const fs::path dir = fresh_dir("full_ingest");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string()}).code, 0);
  const std::string before = file_bytes(archive);
  // Room for the copy-on-write copy of the archive, not for a 2219-frame stream more.
  const RunResult full = run_with_file_limit(
      {"ingest", "--archive", archive.string(), (kSample / "14_07.bvh").string()}, before.size() + 16384, dir);
  EXPECT_EQ(full.code, 3) << full.err;
  EXPECT_NE(full.err.find(archive.string()), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;  // strerror(EFBIG)
  EXPECT_EQ(file_bytes(archive), before);
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
  expect_verifies(archive);

  const RunResult rerun = run({"ingest", "--archive", archive.string(), (kSample / "14_07.bvh").string()});
  EXPECT_EQ(rerun.code, 0) << rerun.err;
  EXPECT_EQ(session_names(archive), (std::vector<std::string>{"05_01", "14_07"}));
  expect_verifies(archive);
}

TEST(Faults, DiskFullDuringDeriveKeepsTheArchiveAndARerunCompletes) {
  const fs::path dir = fresh_dir("full_derive");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string(),
                 (kSample / "cmu-13_26.bvh").string()})
                .code,
            0);
  const RunResult segment = run({"segment", "--archive", archive.string()});
  ASSERT_EQ(segment.code, 0) << segment.err;
  const std::string before = file_bytes(archive);
  const RunResult full = run_with_file_limit({"derive", "--archive", archive.string()}, before.size() + 4096, dir);
  EXPECT_EQ(full.code, 3) << full.err;
  EXPECT_NE(full.err.find(archive.string()), std::string::npos) << full.err;
  EXPECT_EQ(file_bytes(archive), before);
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
  expect_verifies(archive);

  const RunResult rerun = run({"derive", "--archive", archive.string()});
  EXPECT_EQ(rerun.code, 0) << rerun.err;
  const io::ArchiveReader reader(archive.string());
  EXPECT_TRUE(reader.exists("/vocab/05_01"));
  EXPECT_TRUE(reader.exists("/vocab/cmu-13_26"));
}

// Byte offsets of chunk 0 of a dataset, as HDF5 reports them.
std::pair<haddr_t, hsize_t> first_chunk(const fs::path& path, const std::string& dataset) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t offset[3] = {0, 0, 0};
  unsigned mask = 0;
  haddr_t address = 0;
  hsize_t size = 0;
  EXPECT_GE(H5Dget_chunk_info(d, space, 0, offset, &mask, &address, &size), 0) << dataset;
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(file);
  return {address, size};
}

TEST(Faults, InspectVerifyNamesTheDamagedDatasetAndExits2) {
  const fs::path dir = fresh_dir("verify");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string(),
                 (kSample / "cmu-13_26.bvh").string()})
                .code,
            0);
  expect_verifies(archive);
  const std::string damaged = "/sessions/cmu-13_26/streams/cmu-13_26/frames";
  const auto [address, size] = first_chunk(archive, damaged);
  ASSERT_GT(size, 16u);
  {
    std::fstream file(archive, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(address + size / 2));
    file.write("\xde\xad\xbe\xef", 4);
  }
  const RunResult verify = run({"inspect", archive.string(), "--verify"});
  EXPECT_EQ(verify.code, 2);
  EXPECT_NE(verify.out.find("damaged: " + archive.string() + ":" + damaged + ":"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find(", 1 damaged"), std::string::npos) << verify.out;
  // The other session still segments; the damaged one fails naming its dataset.
  const RunResult segment = run({"segment", "--archive", archive.string(), "--session", "05_01"});
  EXPECT_EQ(segment.code, 0) << segment.err;
  const RunResult bad = run({"segment", "--archive", archive.string(), "--session", "cmu-13_26"});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find(damaged), std::string::npos) << bad.err;
}

// The fuzz inputs that crashed or hung HDF5 1.10's global heap (format_version 1,
// variable-length strings): inspect refuses the version, --verify names the string
// dataset it does not read; both exit 2, neither reads the heap.
TEST(Faults, InspectOfVariableLengthFuzzInputsExits2NamingWhatIsNotRead) {
  const fs::path dir = fs::path(MV_TEST_DATA_DIR) / "fuzz-regressions";
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"archive-vlen-length-3gb.h5", "/sessions/tiny/streams/tiny/channels"},
      {"archive-hang-global-heap.h5", "/sessions/tiny/streams/tiny/channels"},
      {"archive-heap-overflow-H5HG_read.h5", "/sessions/two_joints_crlf_bom/streams/two_joints_crlf_bom/channels"}};
  for (const auto& [name, dataset] : inputs) {
    const std::string archive = (dir / name).string();
    const RunResult inspect = run({"inspect", archive});
    EXPECT_EQ(inspect.code, 2) << name << inspect.err;
    EXPECT_NE(inspect.err.find(archive + ": archive format_version 1"), std::string::npos) << inspect.err;
    EXPECT_NE(inspect.err.find("re-ingest"), std::string::npos) << inspect.err;
    const RunResult verify = run({"inspect", archive, "--verify"});
    EXPECT_EQ(verify.code, 2) << name << verify.out << verify.err;
    EXPECT_NE(verify.out.find("damaged: " + archive + ":" + dataset + ": unsupported: variable-length"),
              std::string::npos)
        << verify.out;
  }
}

TEST(Faults, SecondStageWriterIsRefusedWithTheHolderPid) {
  const fs::path dir = fresh_dir("busy_stage");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string()}).code, 0);
  const std::string before = file_bytes(archive);
  {
    io::ArchiveWriter holder(archive.string(), "test");
    for (const char* stage : {"segment", "derive"}) {
      const RunResult busy = run({stage, "--archive", archive.string()});
      EXPECT_EQ(busy.code, 1) << stage << ": " << busy.err;
      EXPECT_NE(busy.err.find("is in use by another motionvocab process (pid " + std::to_string(getpid()) + ")"),
                std::string::npos)
          << busy.err;
    }
  }
  EXPECT_EQ(file_bytes(archive), before);
}

TEST(Faults, TwoIngestsAtOnceNeverCorruptTheArchive) {
  const fs::path dir = fresh_dir("two_at_once");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string()}).code, 0);
  const std::vector<std::string> files = {"14_07.bvh", "cmu-13_26.bvh"};
  std::vector<pid_t> pids;
  for (std::size_t i = 0; i < files.size(); ++i) {
    pids.push_back(test::spawn({"ingest", "--archive", archive.string(), (kSample / files[i]).string()},
                               dir / (std::to_string(i) + ".out"), dir / (std::to_string(i) + ".err")));
  }
  std::vector<std::string> expected = {"05_01"};
  for (std::size_t i = 0; i < files.size(); ++i) {
    const int code = test::wait_for(pids[i]);
    const std::string err = file_bytes(dir / (std::to_string(i) + ".err"));
    if (code == 0) {
      expected.push_back(fs::path(files[i]).stem().string());
    } else {  // the only acceptable failure: the other one held the lock
      EXPECT_EQ(code, 1) << err;
      EXPECT_NE(err.find("is in use by another motionvocab process (pid "), std::string::npos) << err;
    }
  }
  std::vector<std::string> names = session_names(archive);
  std::sort(names.begin(), names.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  EXPECT_GE(expected.size(), 2u);
  expect_verifies(archive);
}

TEST(Faults, SigtermStopsIngestBetweenFilesAndARerunResumes) {
  const fs::path dir = fresh_dir("sigterm");
  const fs::path archive = dir / "a.h5";
  const fs::path err = dir / "ingest.err";
  const pid_t pid = test::spawn({"ingest", "--archive", archive.string(), kSample.string()}, dir / "ingest.out", err);
  // Signal as soon as the first session is written: three files are still to go.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (file_bytes(err).find("added as") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGTERM);
  const int code = test::wait_for(pid);
  const std::string log = file_bytes(err);
  EXPECT_EQ(code, 128 + SIGTERM) << log;
  EXPECT_NE(log.find("stopped by SIGTERM"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
  const std::size_t kept = session_names(archive).size();
  EXPECT_GE(kept, 1u);
  EXPECT_LT(kept, 4u);
  expect_verifies(archive);

  const RunResult rerun = run({"ingest", "--archive", archive.string(), kSample.string()});
  EXPECT_EQ(rerun.code, 0) << rerun.err;
  EXPECT_EQ(session_names(archive).size(), 4u);
  EXPECT_NE(rerun.err.find("skipped, identical content"), std::string::npos) << rerun.err;
}

}  // namespace
}  // namespace mv
