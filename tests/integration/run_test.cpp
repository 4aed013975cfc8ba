// `motionvocab run` end to end on the bundled CMU sample: the demo config, provenance,
// resume by stamps (a rerun skips everything; a changed parameter reruns its stage and the
// ones after only), determinism across thread counts, kill-and-resume, config errors and
// rejected inputs. Expected values come from outside the code under test: the inputs'
// SHA-256 from data/sample/README.md's files (hashed here with OpenSSL through io::sha256),
// session and stream counts from the inputs given.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "io/archive/archive.hpp"
#include "io/archive/run_store.hpp"
#include "io/archive/sha256.hpp"
#include "run_binary.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

const fs::path kSample = MV_SAMPLE_DATA_DIR;
const fs::path kConfigs = MV_CONFIGS_DIR;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("run", name); }

/// A small, quick job: two BVH files (two skeleton conventions), few samples.
std::vector<std::string> small_job(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--quiet",
                                   "run",
                                   (kConfigs / "demo.yaml").string(),
                                   "--input",
                                   (kSample / "05_01.bvh").string(),
                                   "--input",
                                   (kSample / "cmu-13_26.bvh").string(),
                                   "--output",
                                   out.string(),
                                   "--set",
                                   "derive.sampling.samples=12",
                                   "--set",
                                   "synth.frames=120",
                                   "--no-report"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

/// Every dataset under `group` with its values as text: what "the same results" means.
void collect_datasets(const io::ArchiveReader& archive, const std::string& group,
                      std::map<std::string, std::string>& out) {
  for (const std::string& child : archive.children(group)) {
    const std::string path = group + "/" + child;
    try {
      const io::ArrayData<double> a = archive.read_array<double>(path);
      std::string text;
      for (std::size_t s : a.shape) text += std::to_string(s) + "x";
      text.append(reinterpret_cast<const char*>(a.values.data()), a.values.size() * sizeof(double));
      out[path] = text;
      continue;
    } catch (const std::exception&) {
    }
    try {
      std::string text;
      for (const std::string& s : archive.read_strings(path)) text += s + '\n';
      out[path] = text;
      continue;
    } catch (const std::exception&) {
    }
    collect_datasets(archive, path, out);
  }
}

std::map<std::string, std::string> vocabulary_datasets(const fs::path& archive_path) {
  io::ArchiveReader archive(archive_path.string());
  std::map<std::string, std::string> out;
  collect_datasets(archive, "/vocab", out);
  for (const std::string& session : archive.session_names()) {
    for (const io::StreamInfo& stream : archive.session(session).streams) {
      const std::string path = "/sessions/" + session + "/streams/" + stream.name;
      for (const char* name : {"segments", "normalized"}) {
        if (archive.exists(path + "/" + name)) collect_datasets(archive, path, out);
      }
    }
  }
  return out;
}

/// Every synthesised file (BVH and JSON records, not the manifest) by relative path.
std::map<std::string, std::string> synth_files(const fs::path& synth_dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(synth_dir)) return out;
  for (const auto& entry : fs::recursive_directory_iterator(synth_dir)) {
    if (entry.is_regular_file()) out[fs::relative(entry.path(), synth_dir).string()] = test::file_bytes(entry.path());
  }
  return out;
}

std::string stage_status(const io::RunRecord& record, const std::string& session, const std::string& stage) {
  for (const io::RunSession& s : record.sessions) {
    if (s.session != session) continue;
    for (const io::RunStage& st : s.stages) {
      if (st.stage == stage) return st.status;
    }
  }
  return "absent";
}

TEST(Run, DemoConfigEndToEndWithProvenance) {
  const fs::path out = fresh_dir("demo");
  const test::RunResult r = test::run({"--quiet", "run", (kConfigs / "demo.yaml").string(), "--output", out.string(),
                                       "--set", "derive.sampling.samples=20", "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  // The table: one row per sample file (each its own session) and a total.
  for (const char* session : {"05_01", "14_07", "86_01", "cmu-13_26"})
    EXPECT_NE(r.out.find(session), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total"), std::string::npos);
  // The last stage: the report, with a page per session.
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "report" / "report.json"));

  io::ArchiveReader archive((out / "archive.h5").string());
  EXPECT_EQ(archive.session_names().size(), 4u);
  const std::vector<io::RunRecord> runs = io::read_run_records(archive);
  ASSERT_EQ(runs.size(), 1u);
  const io::RunRecord& run = runs[0];
  EXPECT_EQ(run.status, "complete");
  EXPECT_EQ(run.config_hash, io::sha256_hex(run.config));
  EXPECT_NE(run.config.find("samples: 20"), std::string::npos) << "the effective config, with the override";
  EXPECT_EQ(run.config_source, (kConfigs / "demo.yaml").string());
  EXPECT_EQ(run.threads, 2);
  EXPECT_EQ(run.tool_version, std::string("motionvocab ") + MV_VERSION);
  EXPECT_FALSE(run.started.empty());
  EXPECT_GE(run.finished, run.started);
  // Inputs with their hashes: the four capture files (the ASF is the AMC's skeleton).
  ASSERT_EQ(run.input_files.size(), 4u);
  for (std::size_t i = 0; i < run.input_files.size(); ++i) {
    EXPECT_EQ(run.input_sha256[i], io::sha256_file(run.input_files[i])) << run.input_files[i];
  }
  ASSERT_EQ(run.sessions.size(), 4u);
  for (const io::RunSession& s : run.sessions) {
    EXPECT_GT(s.frames, 0) << s.session;
    EXPECT_GT(s.segments, 0) << s.session;
    EXPECT_GT(s.primitives, 0) << s.session;
    ASSERT_EQ(s.stages.size(), 4u);
    for (const io::RunStage& st : s.stages) {
      EXPECT_EQ(st.status, "done") << s.session << " " << st.stage << ": " << st.message;
      EXPECT_GT(st.seconds, 0.0);
    }
    // The counts in provenance are the archive's.
    EXPECT_EQ(archive.read_attribute<std::int64_t>("/vocab/" + s.session, "primitive_count"), s.primitives);
    EXPECT_EQ(archive.read_attribute<std::int64_t>("/vocab/" + s.session, "behavior_count"), s.behaviors);
    // One synthesised stream per behavior, and the manifest.
    std::ifstream manifest(out / "synth" / s.session / "synth.json");
    ASSERT_TRUE(manifest) << s.session;
    const nlohmann::json m = nlohmann::json::parse(manifest);
    EXPECT_EQ(m["files"].size(), static_cast<std::size_t>(s.behaviors));
    for (const auto& f : m["files"]) EXPECT_TRUE(fs::exists(out / "synth" / s.session / f["bvh"].get<std::string>()));
  }
}

TEST(Run, RerunSkipsEverythingAndChangedParameterRerunsItsStageOnwards) {
  const fs::path out = fresh_dir("resume");
  ASSERT_EQ(test::run(small_job(out)).code, 0);
  const auto vocab = vocabulary_datasets(out / "archive.h5");
  const auto synth = synth_files(out / "synth");
  ASSERT_FALSE(vocab.empty());
  ASSERT_FALSE(synth.empty());

  const test::RunResult again = test::run(small_job(out));
  ASSERT_EQ(again.code, 0) << again.err;
  {
    io::ArchiveReader archive((out / "archive.h5").string());
    const auto runs = io::read_run_records(archive);
    ASSERT_EQ(runs.size(), 2u);
    for (const char* session : {"05_01", "cmu-13_26"}) {
      for (const char* stage : {"ingest", "segment", "derive", "synth"}) {
        EXPECT_EQ(stage_status(runs[1], session, stage), "skipped") << session << " " << stage;
      }
    }
  }
  EXPECT_EQ(vocabulary_datasets(out / "archive.h5"), vocab);
  EXPECT_EQ(synth_files(out / "synth"), synth);

  // A derive parameter: segmentation stays, derive and synth rerun.
  ASSERT_EQ(test::run(small_job(out, {"--set", "derive.sampling.seed=7"})).code, 0);
  {
    io::ArchiveReader archive((out / "archive.h5").string());
    const auto runs = io::read_run_records(archive);
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_EQ(stage_status(runs[2], "05_01", "segment"), "skipped");
    EXPECT_EQ(stage_status(runs[2], "05_01", "derive"), "done");
    EXPECT_EQ(stage_status(runs[2], "05_01", "synth"), "done");
  }
  // A synth parameter: only synth reruns.
  ASSERT_EQ(test::run(small_job(out, {"--set", "derive.sampling.seed=7", "--set", "synth.seed=3"})).code, 0);
  {
    io::ArchiveReader archive((out / "archive.h5").string());
    const auto runs = io::read_run_records(archive);
    ASSERT_EQ(runs.size(), 4u);
    EXPECT_EQ(stage_status(runs[3], "cmu-13_26", "segment"), "skipped");
    EXPECT_EQ(stage_status(runs[3], "cmu-13_26", "derive"), "skipped");
    EXPECT_EQ(stage_status(runs[3], "cmu-13_26", "synth"), "done");
  }
  // --force recomputes, to the same results as the first run's parameters give.
  ASSERT_EQ(test::run(small_job(out, {"--force"})).code, 0);
  EXPECT_EQ(vocabulary_datasets(out / "archive.h5"), vocab);
  EXPECT_EQ(synth_files(out / "synth"), synth);
}

TEST(Run, SameResultsAtOneTwoAndEightThreads) {
  std::map<std::string, std::string> vocab, synth;
  for (const char* threads : {"1", "2", "8"}) {
    const fs::path out = fresh_dir(std::string("threads") + threads);
    const test::RunResult r = test::run(small_job(out, {"--threads", threads}));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto v = vocabulary_datasets(out / "archive.h5");
    const auto s = synth_files(out / "synth");
    if (vocab.empty()) {
      vocab = v;
      synth = s;
      continue;
    }
    EXPECT_EQ(v, vocab) << threads << " threads";
    EXPECT_EQ(s, synth) << threads << " threads";
  }
}

TEST(Run, KilledAtRandomMomentsThenResumedGivesTheCleanRunsResults) {
  const fs::path clean = fresh_dir("kill-clean");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run(small_job(clean, {"--commit-interval", "0"})).code, 0);
  const double clean_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto vocab = vocabulary_datasets(clean / "archive.h5");
  const auto synth = synth_files(clean / "synth");

  const fs::path out = fresh_dir("kill");
  std::mt19937 random(20261214);
  std::uniform_real_distribution<double> moment(0.05, 0.95);
  int kills = 0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    const fs::path log = out.parent_path() / "kill.log";
    const pid_t pid = test::spawn(small_job(out, {"--commit-interval", "0"}), log, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(random) * clean_s));
    if (kill(pid, SIGKILL) == 0) ++kills;
    test::wait_for(pid);
    // Whatever the moment, the archive opens (or was never created).
    if (fs::exists(out / "archive.h5")) {
      EXPECT_NO_THROW(io::ArchiveReader((out / "archive.h5").string()));
    }
  }
  EXPECT_GE(kills, 3);
  const test::RunResult resumed = test::run(small_job(out, {"--commit-interval", "0"}));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(vocabulary_datasets(out / "archive.h5"), vocab);
  EXPECT_EQ(synth_files(out / "synth"), synth);
}

TEST(Run, ConfigErrorsAreRejectedBeforeAnyWork) {
  const fs::path out = fresh_dir("config-errors");
  struct Case {
    std::string override_text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"derive.no_such_key=1", "derive.no_such_key"},
      {"segment.kcs.window_s=fast", "segment.kcs.window_s"},
      {"max_sessions_in_flight=0", "max_sessions_in_flight"},
      {"ingest.grouping=per_planet", "ingest.grouping"},
  };
  for (const Case& c : cases) {
    const test::RunResult r = test::run(small_job(out, {"--set", c.override_text}));
    EXPECT_EQ(r.code, 1) << c.override_text;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.override_text << ": " << r.err;
    EXPECT_FALSE(fs::exists(out / "archive.h5")) << c.override_text;
  }
  const test::RunResult pattern =
      test::run(small_job(out, {"--set", "ingest.grouping=per_pattern", "--set", "ingest.session_pattern=[a-"}));
  EXPECT_EQ(pattern.code, 1);
  EXPECT_NE(pattern.err.find("ingest.session_pattern"), std::string::npos) << pattern.err;
}

TEST(Run, RejectedInputIsReportedWhileTheOthersComplete) {
  const fs::path out = fresh_dir("rejected");
  const fs::path bad = out.parent_path() / "rejected-broken.bvh";
  {
    std::ofstream f(bad);
    f << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";  // truncated: OFFSET needs three numbers
  }
  const test::RunResult r = test::run(small_job(out, {"--input", bad.string()}));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rejected-broken.bvh:"), std::string::npos) << r.err;
  io::ArchiveReader archive((out / "archive.h5").string());
  const auto runs = io::read_run_records(archive);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, "complete with rejected inputs");
  EXPECT_EQ(stage_status(runs[0], "05_01", "synth"), "done");
  EXPECT_EQ(stage_status(runs[0], "cmu-13_26", "synth"), "done");
  EXPECT_EQ(stage_status(runs[0], "rejected-broken", "ingest"), "failed");
}

// Every take gets a vocabulary: a folder holding one short take (05_01's first 300 frames,
// 2.5 s) runs through with exit 0, a vocabulary, and a warning that says what was adapted.
TEST(Run, AShortTakeGetsASmallVocabularyWithAWarning) {
  const fs::path out = fresh_dir("short");
  const fs::path in = out.parent_path() / "short-input";
  fs::remove_all(in);
  fs::create_directories(in);
  {
    std::ifstream source(kSample / "05_01.bvh");
    std::ofstream cut(in / "short.bvh");
    std::string line;
    int motion_lines = -1;
    while (std::getline(source, line) && motion_lines < 300) {
      if (line.rfind("Frames:", 0) == 0) line = "Frames: 300";
      cut << line << "\n";
      if (motion_lines >= 0) ++motion_lines;
      if (line.rfind("Frame Time:", 0) == 0) motion_lines = 0;
    }
  }
  const test::RunResult r =
      test::run({"run", (kConfigs / "demo.yaml").string(), "--input", in.string(), "--output", out.string(), "--set",
                 "derive.sampling.samples=4", "--set", "synth.frames=30", "--no-report", "--progress", "none"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("short: primitive embedding:"), std::string::npos) << r.err;
  io::ArchiveReader archive((out / "archive.h5").string());
  EXPECT_TRUE(archive.exists("/vocab/short/behavior_of"));
  EXPECT_GE(archive.read_attribute<std::int64_t>("/vocab/short", "behavior_count"), 1);
}

TEST(Run, PerDirectoryGroupingMakesOneSessionOfSeveralStreams) {
  const fs::path out = fresh_dir("grouping");
  const fs::path day = out.parent_path() / "grouping-input" / "subject05";
  fs::remove_all(day.parent_path());
  fs::create_directories(day);
  fs::copy_file(kSample / "05_01.bvh", day / "05_01.bvh");
  // A second take of the same subject: the same file shifted by one frame would be new
  // content; a copy would be skipped as identical. Use the other DAZ-convention file.
  fs::copy_file(kSample / "14_07.bvh", day / "14_07.bvh");
  const test::RunResult r =
      test::run({"--quiet", "run", (kConfigs / "demo.yaml").string(), "--input", day.string(), "--output", out.string(),
                 "--set", "ingest.grouping=per_directory", "--set", "derive.sampling.samples=12"});
  ASSERT_EQ(r.code, 0) << r.err;
  io::ArchiveReader archive((out / "archive.h5").string());
  ASSERT_EQ(archive.session_names(), std::vector<std::string>{"subject05"});
  EXPECT_EQ(archive.session("subject05").streams.size(), 2u);
  EXPECT_TRUE(archive.exists("/vocab/subject05/primitive_of"));
}

// Runs only as the ctest `run_mpi_two_ranks` (tests/CMakeLists.txt), which sets
// MV_MPIEXEC when the build has MPI: a 2-rank run on localhost equals the 1-process run.
TEST(Run, GlobalVocabularyAfterTheSessionsWithItsOwnProvenanceEntry) {
  const fs::path out = fresh_dir("global");
  std::vector<std::string> args = small_job(out, {"--set", "global.enabled=true"});
  // Two takes of one skeleton convention: both in the global vocabulary.
  args[6] = (kSample / "14_07.bvh").string();
  const test::RunResult first = test::run(args);
  ASSERT_EQ(first.code, 0) << first.err;
  const test::RunResult again = test::run(args);
  ASSERT_EQ(again.code, 0) << again.err;
  io::ArchiveReader archive((out / "archive.h5").string());
  ASSERT_TRUE(archive.exists("/vocab/_global/primitive_of"));
  const auto runs = io::read_run_records(archive);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(stage_status(runs[0], "_global", "derive"), "done");
  EXPECT_EQ(stage_status(runs[1], "_global", "derive"), "skipped");
  const io::RunSession& global = runs[0].sessions.back();
  ASSERT_EQ(global.session, "_global");
  ASSERT_EQ(global.stages.size(), 4u);
  EXPECT_EQ(global.stages[2].message, "method exact / pca");  // the default regimes embed by PCA
  EXPECT_EQ(stage_status(runs[0], "_global", "ingest"), "n/a");
  EXPECT_EQ(global.segments, runs[0].sessions[0].segments + runs[0].sessions[1].segments);
  EXPECT_EQ(global.primitives,
            static_cast<int>(archive.read_attribute<std::int64_t>("/vocab/_global", "primitive_count")));
  EXPECT_EQ(archive.read_strings("/vocab/_global/session_names"), archive.session_names());

  // Another skeleton convention cannot join: the global vocabulary says which was left out.
  const fs::path mixed = fresh_dir("global-mixed");
  ASSERT_EQ(test::run(small_job(mixed, {"--set", "global.enabled=true"})).code, 0);
  const auto mixed_runs = io::read_run_records(io::ArchiveReader((mixed / "archive.h5").string()));
  EXPECT_EQ(stage_status(mixed_runs[0], "_global", "derive"), "done");
  EXPECT_NE(mixed_runs[0].sessions.back().stages[2].message.find("left out cmu-13_26"), std::string::npos)
      << mixed_runs[0].sessions.back().stages[2].message;
}

TEST(RunMpi, TwoRanksGiveTheSingleProcessResults) {
  const char* mpiexec = std::getenv("MV_MPIEXEC");
  if (mpiexec == nullptr) GTEST_SKIP() << "not built with MV_WITH_MPI (or not run through ctest's run_mpi_two_ranks)";
  // With the global vocabulary: the root derives it after merging the ranks' parts.
  const fs::path single = fresh_dir("mpi-single");
  ASSERT_EQ(test::run(small_job(single, {"--set", "global.enabled=true"})).code, 0);
  const fs::path out = fresh_dir("mpi-two");
  std::string command = std::string(mpiexec) + " --allow-run-as-root --oversubscribe -np 2 " + MV_BINARY;
  for (const std::string& arg : small_job(out, {"--threads", "1", "--set", "global.enabled=true"}))
    command += " '" + arg + "'";
  command += " > '" + (out.parent_path() / "mpi.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << test::file_bytes(out.parent_path() / "mpi.log");
  EXPECT_EQ(vocabulary_datasets(out / "archive.h5"), vocabulary_datasets(single / "archive.h5"));
  EXPECT_EQ(synth_files(out / "synth"), synth_files(single / "synth"));
  io::ArchiveReader archive((out / "archive.h5").string());
  EXPECT_EQ(archive.session_names(), io::ArchiveReader((single / "archive.h5").string()).session_names());
  const auto runs = io::read_run_records(archive);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].ranks, 2);
  ASSERT_EQ(runs[0].sessions.size(), 3u);
  EXPECT_EQ(stage_status(runs[0], "_global", "derive"), "done");
  // Each rank wrote its own part.
  EXPECT_TRUE(fs::exists(out / "parts" / "rank-0-of-2.h5"));
  EXPECT_TRUE(fs::exists(out / "parts" / "rank-1-of-2.h5"));
}

}  // namespace
}  // namespace mv
