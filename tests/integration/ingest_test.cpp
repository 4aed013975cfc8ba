// `motionvocab ingest` and `inspect` end to end: the real binary on the bundled CMU files.
// Expected values come from outside the code under test: frame counts and SHA-256 from
// data/sample/README.md, channel counts from the files' own CHANNELS / dof lines.
// The kill test SIGKILLs ingest at random moments and checks that the archive always
// opens and holds only complete sessions, and that a re-ingest then completes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "io/archive/archive.hpp"
#include "io/archive/sha256.hpp"
#include "io/motion/motion_file.hpp"
#include "run_binary.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSample = MV_SAMPLE_DATA_DIR;

struct SampleFile {
  std::string name;
  std::int64_t frames;
  int channels;
};
// Frames: data/sample/README.md and the BVH `Frames:` lines. Channels: the sum of the BVH
// CHANNELS lines; for 86.asf, 6 root channels plus one per `dof` token.
const std::vector<SampleFile> kSampleFiles = {
    {"05_01.bvh", 599, 132}, {"14_07.bvh", 2219, 132}, {"86_01.amc", 4579, 62}, {"cmu-13_26.bvh", 3029, 96}};

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("ingest", name); }

using test::file_bytes;
using test::run;
using test::RunResult;
using test::spawn;
using test::wait_for;

void write_bytes(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

json inspect_json(const fs::path& archive) {
  const RunResult result = run({"inspect", archive.string(), "--json"});
  EXPECT_EQ(result.code, 0) << result.err;
  return json::parse(result.out);
}

// Stream name -> its JSON entry, over all sessions.
std::map<std::string, json> streams_by_session(const json& model) {
  std::map<std::string, json> streams;
  for (const json& session : model["sessions"]) {
    for (const json& stream : session["streams"]) {
      streams[session["name"].get<std::string>() + "/" + stream["name"].get<std::string>()] = stream;
    }
  }
  return streams;
}

std::vector<std::string> session_names(const json& model) {
  std::vector<std::string> names;
  for (const json& session : model["sessions"]) names.push_back(session["name"]);
  return names;
}

// A copy of `source` whose last digit differs (the last value of the last frame): parses
// the same, hashes differently.
void write_variant(const fs::path& source, const fs::path& target, int variant) {
  std::string bytes = file_bytes(source);
  const std::size_t last_digit = bytes.find_last_of("0123456789");
  ASSERT_NE(last_digit, std::string::npos);
  const int digit = bytes[last_digit] - '0';
  bytes[last_digit] = static_cast<char>('0' + (digit + 1 + variant) % 10);
  write_bytes(target, bytes);
}

TEST(Ingest, AllSampleFilesGoInAndInspectListsThem) {
  const fs::path archive = fresh_dir("sample") / "a.h5";
  const RunResult ingest = run({"ingest", "--archive", archive.string(), kSample.string()});
  ASSERT_EQ(ingest.code, 0) << ingest.err;
  EXPECT_NE(ingest.err.find("4 added, 0 skipped (already present), 0 rejected"), std::string::npos) << ingest.err;

  const json model = inspect_json(archive);
  EXPECT_EQ(model["format"], "motionvocab-archive");
  EXPECT_EQ(model["format_version"], 2);
  EXPECT_EQ(model["created_by"], std::string("motionvocab ") + MV_VERSION);
  // Directory contents sorted by path, each file its own session named by its stem.
  EXPECT_EQ(session_names(model), (std::vector<std::string>{"05_01", "14_07", "86_01", "cmu-13_26"}));
  const auto streams = streams_by_session(model);
  ASSERT_EQ(streams.size(), 4u);
  std::int64_t total = 0;
  for (const SampleFile& file : kSampleFiles) {
    const std::string stem = fs::path(file.name).stem().string();
    SCOPED_TRACE(file.name);
    ASSERT_TRUE(streams.contains(stem + "/" + stem));
    const json& stream = streams.at(stem + "/" + stem);
    EXPECT_EQ(stream["frames"], file.frames);
    EXPECT_EQ(stream["channels"], file.channels);
    EXPECT_NEAR(stream["fps"].get<double>(), 120.0, 1e-3);
    EXPECT_NEAR(stream["duration_s"].get<double>(), file.frames / 120.0, 1e-3);
    EXPECT_EQ(stream["order"], 0);
    EXPECT_EQ(fs::path(stream["source_path"].get<std::string>()), fs::absolute(kSample / file.name).lexically_normal());
    EXPECT_EQ(stream["tool_version"], std::string("motionvocab ") + MV_VERSION);
    EXPECT_EQ(stream["ingested_at"].get<std::string>().size(), 20u);  // 2024-05-01T12:00:00Z
    EXPECT_FALSE(stream["stages"]["segmented"].get<bool>());
    total += file.frames;
  }
  EXPECT_EQ(model["totals"]["frames"], total);
  // SHA-256 as published in data/sample/README.md.
  EXPECT_EQ(streams.at("14_07/14_07")["source_sha256"],
            "fcc92043e4e1f85e9239c58c2419c02ebf6b781a50945cb619779ea07377cd24");
  EXPECT_EQ(streams.at("05_01/05_01")["source_sha256"],
            "6f8ac721348bc843fa88ad7be8eae47e299e0cf3a187c7fbddf0302af6d7c8c1");
  EXPECT_EQ(streams.at("cmu-13_26/cmu-13_26")["source_sha256"],
            "73ac49cfdb65ac0c85a4a931c2c408720ec7e125f2753a68d64e5f0322c3cab4");
  for (const json& session : model["sessions"]) EXPECT_FALSE(session["stages"]["vocab"].get<bool>());

  // The archived frames are the parsed file's, bit for bit.
  const io::ArchiveReader reader(archive.string());
  for (const SampleFile& file : kSampleFiles) {
    const std::string stem = fs::path(file.name).stem().string();
    const Motion archived = reader.read_motion(stem, stem);
    const Motion parsed = io::read_motion_file((kSample / file.name).string());
    ASSERT_EQ(archived.frames.rows(), parsed.frames.rows());
    ASSERT_EQ(archived.frames.cols(), parsed.frames.cols());
    EXPECT_EQ(std::memcmp(archived.frames.data(), parsed.frames.data(), sizeof(float) * parsed.frames.size()), 0)
        << file.name;
    EXPECT_EQ(archived.skeleton.channel_names(), parsed.skeleton.channel_names());
    EXPECT_EQ(archived.skeleton.metres_per_unit.has_value(), file.name == "86_01.amc");
  }

  // The text table names every session and stream.
  const RunResult text = run({"inspect", archive.string()});
  ASSERT_EQ(text.code, 0) << text.err;
  for (const char* name : {"05_01", "14_07", "86_01", "cmu-13_26", "4579", "2219"}) {
    EXPECT_NE(text.out.find(name), std::string::npos) << name << "\n" << text.out;
  }
}

TEST(Ingest, ReingestIsIdempotent) {
  const fs::path archive = fresh_dir("idempotent") / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), kSample.string()}).code, 0);
  const std::string before = file_bytes(archive);
  const RunResult again = run({"ingest", "--archive", archive.string(), kSample.string()});
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("0 added, 4 skipped (already present), 0 rejected"), std::string::npos) << again.err;
  EXPECT_EQ(file_bytes(archive), before);  // untouched, byte for byte
  // Same content under another name and in a session of its own: still the same content.
  const fs::path copy = archive.parent_path() / "renamed.bvh";
  fs::copy_file(kSample / "05_01.bvh", copy);
  const RunResult renamed = run({"ingest", "--archive", archive.string(), "--session", "other", copy.string()});
  EXPECT_EQ(renamed.code, 0);
  EXPECT_NE(renamed.err.find("0 added, 1 skipped"), std::string::npos) << renamed.err;
  EXPECT_EQ(file_bytes(archive), before);
}

TEST(Ingest, ForceRewritesPresentContentInPlace) {
  const fs::path archive = fresh_dir("force") / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), kSample.string()}).code, 0);
  const json before = inspect_json(archive);
  const RunResult forced = run({"ingest", "--archive", archive.string(), "--force", (kSample / "14_07.bvh").string()});
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_NE(forced.err.find("1 added (1 replaced), 0 skipped"), std::string::npos) << forced.err;
  const json after = inspect_json(archive);
  EXPECT_EQ(session_names(after), session_names(before));
  EXPECT_EQ(streams_by_session(after).at("14_07/14_07")["frames"], 2219);
  EXPECT_EQ(after["totals"]["streams"], 4);
}

TEST(Ingest, RejectedFilesAreReportedAndTheOthersGoIn) {
  const fs::path dir = fresh_dir("rejected");
  const fs::path inputs = dir / "in";
  fs::create_directories(inputs);
  fs::copy_file(kSample / "05_01.bvh", inputs / "a_good.bvh");
  fs::copy_file(kSample / "cmu-13_26.bvh", inputs / "c_good.bvh");
  const std::string whole = file_bytes(kSample / "14_07.bvh");
  write_bytes(inputs / "b_truncated.bvh", whole.substr(0, whole.size() / 3));  // ends mid-frame
  write_bytes(inputs / "d_empty.bvh", "");
  const fs::path archive = dir / "a.h5";
  const RunResult ingest =
      run({"ingest", "--archive", archive.string(), inputs.string(), (dir / "missing.bvh").string()});
  EXPECT_EQ(ingest.code, 2) << ingest.err;
  EXPECT_NE(ingest.err.find("2 added, 0 skipped (already present), 3 rejected"), std::string::npos) << ingest.err;
  // file:line: reason, for each rejected file.
  EXPECT_NE(ingest.err.find("b_truncated.bvh:"), std::string::npos) << ingest.err;
  EXPECT_NE(ingest.err.find("d_empty.bvh:"), std::string::npos) << ingest.err;
  EXPECT_NE(ingest.err.find("missing.bvh: no such file"), std::string::npos) << ingest.err;
  const json model = inspect_json(archive);
  EXPECT_EQ(session_names(model), (std::vector<std::string>{"a_good", "c_good"}));
  EXPECT_EQ(streams_by_session(model).at("a_good/a_good")["frames"], 599);
  EXPECT_EQ(streams_by_session(model).at("c_good/c_good")["frames"], 3029);
}

TEST(Ingest, SessionGroupingAndClashSuffixes) {
  const fs::path dir = fresh_dir("sessions");
  const fs::path archive = dir / "a.h5";
  // --session: one session, streams in file-name order whatever the argument order.
  const RunResult grouped =
      run({"ingest", "--archive", archive.string(), "--session", "subject", (kSample / "cmu-13_26.bvh").string(),
           (kSample / "05_01.bvh").string(), (kSample / "14_07.bvh").string()});
  ASSERT_EQ(grouped.code, 0) << grouped.err;
  json model = inspect_json(archive);
  ASSERT_EQ(session_names(model), std::vector<std::string>{"subject"});
  std::vector<std::string> order;
  for (const json& stream : model["sessions"][0]["streams"]) {
    order.push_back(stream["name"]);
    EXPECT_EQ(stream["order"], static_cast<int>(order.size()) - 1);
  }
  EXPECT_EQ(order, (std::vector<std::string>{"05_01", "14_07", "cmu-13_26"}));
  EXPECT_EQ(model["sessions"][0]["n_streams"], 3);

  // Same stems, different content: suffixes for sessions and for streams within a session.
  fs::create_directories(dir / "x");
  fs::create_directories(dir / "y");
  write_variant(kSample / "05_01.bvh", dir / "x" / "05_01.bvh", 0);
  write_variant(kSample / "05_01.bvh", dir / "y" / "05_01.bvh", 1);
  write_variant(kSample / "14_07.bvh", dir / "x" / "14_07.bvh", 0);
  const RunResult separate = run({"ingest", "--archive", archive.string(), (dir / "x" / "05_01.bvh").string(),
                                  (dir / "y" / "05_01.bvh").string()});
  ASSERT_EQ(separate.code, 0) << separate.err;
  const RunResult clash = run({"ingest", "--archive", archive.string(), "--session", "subject",
                               (dir / "x" / "14_07.bvh").string(), (kSample / "86_01.amc").string()});
  ASSERT_EQ(clash.code, 0) << clash.err;
  write_variant(kSample / "05_01.bvh", dir / "x" / "twin.bvh", 2);
  write_variant(kSample / "05_01.bvh", dir / "y" / "twin.bvh", 3);
  const RunResult twins = run({"ingest", "--archive", archive.string(), "--session", "twins",
                               (dir / "y" / "twin.bvh").string(), (dir / "x" / "twin.bvh").string()});
  ASSERT_EQ(twins.code, 0) << twins.err;

  model = inspect_json(archive);
  EXPECT_EQ(session_names(model), (std::vector<std::string>{"subject", "05_01", "05_01_2", "subject_2", "twins"}));
  const auto streams = streams_by_session(model);
  EXPECT_TRUE(streams.contains("05_01/05_01"));
  EXPECT_TRUE(streams.contains("05_01_2/05_01"));
  EXPECT_TRUE(streams.contains("subject_2/14_07"));
  EXPECT_TRUE(streams.contains("subject_2/86_01"));
  // Equal file names: ordered by full path (x before y), the second gets the suffix.
  EXPECT_EQ(streams.at("twins/twin")["source_path"], fs::absolute(dir / "x" / "twin.bvh").lexically_normal().string());
  EXPECT_EQ(streams.at("twins/twin_2")["source_path"],
            fs::absolute(dir / "y" / "twin.bvh").lexically_normal().string());
}

// What generate writes, ingest reads as it means: each folder a session of its name, so the
// generator's own labels (session/stream) score with evaluate as they are.
TEST(Ingest, GeneratedFoldersAreSessionsWhoseLabelsScore) {
  const fs::path dir = fresh_dir("generated");
  const fs::path archive = dir / "a.h5";
  ASSERT_EQ(run({"generate", "--out", (dir / "G").string(), "--sessions", "2", "--minutes", "0.2"}).code, 0);
  const RunResult ingest =
      run({"ingest", "--archive", archive.string(), "--grouping", "per_directory", (dir / "G").string()});
  ASSERT_EQ(ingest.code, 0) << ingest.err;
  const json model = inspect_json(archive);
  EXPECT_EQ(session_names(model), (std::vector<std::string>{"session_01", "session_02"}));
  EXPECT_TRUE(streams_by_session(model).contains("session_02/stream_01"));
  ASSERT_EQ(run({"segment", "--archive", archive.string()}).code, 0);
  ASSERT_EQ(run({"derive", "--archive", archive.string()}).code, 0);
  const RunResult scored =
      run({"evaluate", "--archive", archive.string(), "--labels", (dir / "G" / "labels.csv").string(), "--json"});
  ASSERT_EQ(scored.code, 0) << scored.err;
  const json scores = json::parse(scored.out);
  ASSERT_EQ(scores.size(), 2u) << scored.out;
  EXPECT_EQ(scores[0]["session"], "session_01");
  EXPECT_GT(scores[1]["scores"][0]["behaviors"]["items"].get<int>(), 0);
  EXPECT_EQ(run({"ingest", "--archive", archive.string(), "--grouping", "per_directory", "--session", "x",
                 (dir / "G").string()})
                .code,
            1);  // one way of naming sessions at a time
}

TEST(Ingest, ASecondWriterIsRefusedWithTheHolderPid) {
  const fs::path archive = fresh_dir("busy") / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", archive.string(), (kSample / "05_01.bvh").string()}).code, 0);
  const std::string before = file_bytes(archive);
  {
    io::ArchiveWriter holder(archive.string(), "test");
    const RunResult busy = run({"ingest", "--archive", archive.string(), (kSample / "14_07.bvh").string()});
    EXPECT_EQ(busy.code, 1) << busy.err;
    EXPECT_NE(busy.err.find("archive " + archive.string() + " is in use by another motionvocab process (pid " +
                            std::to_string(getpid()) + ")"),
              std::string::npos)
        << busy.err;
    // inspect does not need the lock.
    EXPECT_EQ(run({"inspect", archive.string()}).code, 0);
  }
  EXPECT_EQ(file_bytes(archive), before);
}

TEST(Ingest, InspectRefusesMissingAndForeignFiles) {
  const fs::path dir = fresh_dir("inspect_errors");
  const RunResult missing = run({"inspect", (dir / "none.h5").string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  const RunResult foreign = run({"inspect", (kSample / "05_01.bvh").string()});
  EXPECT_EQ(foreign.code, 2);
  EXPECT_NE(foreign.err.find("not an HDF5 file"), std::string::npos) << foreign.err;
  EXPECT_EQ(run({"ingest", "--archive", (dir / "a.h5").string(), "--fps", "0", (kSample / "86_01.amc").string()}).code,
            1);
  EXPECT_FALSE(fs::exists(dir / "a.h5"));
}

// ---- The kill test ----

struct Expected {
  std::int64_t frames;
  std::string file;
};

// After a kill: the archive is absent (nothing committed yet) or opens, and every session
// in it is complete: all its streams present with readable frames of the right length, and
// each source present at most once. Returns the number of streams.
std::size_t check_after_kill(const fs::path& archive, const std::map<std::string, Expected>& by_sha,
                             std::size_t streams_per_session) {
  if (!fs::exists(archive)) return 0;
  const json model = inspect_json(archive);  // the binary opens it too
  const io::ArchiveReader reader(archive.string());
  std::set<std::string> seen;
  std::size_t streams = 0;
  for (const io::SessionInfo& session : reader.sessions()) {
    EXPECT_EQ(session.streams.size(), streams_per_session) << session.name;
    for (const io::StreamInfo& stream : session.streams) {
      const std::string& sha = stream.source.source_sha256;
      EXPECT_TRUE(by_sha.contains(sha)) << stream.object_path();
      EXPECT_TRUE(seen.insert(sha).second) << "ingested twice: " << stream.source.source_path;
      if (!by_sha.contains(sha)) continue;
      EXPECT_EQ(stream.n_frames, by_sha.at(sha).frames) << stream.object_path();
      const Motion motion = reader.read_motion(session.name, stream.name);  // checksums verified
      EXPECT_EQ(motion.frames.rows(), stream.n_frames);
      ++streams;
    }
  }
  EXPECT_EQ(model["totals"]["streams"].get<std::size_t>(), streams);
  return streams;
}

TEST(Ingest, SurvivesSigkillAtAnyMomentAndReingestCompletes) {
  const fs::path dir = fresh_dir("kill");
  const fs::path inputs = dir / "in";
  fs::create_directories(inputs);
  fs::copy_file(kSample / "86.asf", inputs / "86.asf");
  constexpr int kCopies = 3;
  std::map<std::string, Expected> by_sha;
  for (const SampleFile& file : kSampleFiles) {
    const fs::path source = kSample / file.name;
    for (int copy = 0; copy < kCopies; ++copy) {
      const fs::path target = inputs / (fs::path(file.name).stem().string() + "_copy" + std::to_string(copy) +
                                        fs::path(file.name).extension().string());
      write_variant(source, target, copy);
      by_sha[io::sha256_file(target.string())] = {file.frames, target.string()};
    }
  }
  ASSERT_EQ(by_sha.size(), kSampleFiles.size() * kCopies);  // all distinct content

  // Uninterrupted reference run: its duration sets the kill moments; its session order is
  // what the interrupted archive must end up with.
  const fs::path reference = dir / "reference.h5";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run({"ingest", "--archive", reference.string(), inputs.string()}).code, 0);
  const double duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(check_after_kill(reference, by_sha, 1), by_sha.size());

  std::mt19937 random(20240501);
  // Up to 0.7 of the reference run: on a loaded machine a later run may be a third faster
  // than the reference and finish before a kill at 0.95 (seen once: "killed 1 vs 2").
  std::uniform_real_distribution<double> moment(0.02, 0.7);
  auto kill_during = [&](const std::vector<std::string>& args) {
    const pid_t pid = spawn(args, dir / "kill.out", dir / "kill.err");
    const double delay_s = moment(random) * duration_s;
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    kill(pid, SIGKILL);
    const int code = wait_for(pid);
    std::cout << "[ kill     ] after " << delay_s << " s of a " << duration_s << " s ingest: exit " << code << "\n";
    return code;
  };

  // Each file its own session: kills land between, during and inside commits. Rounds 0, 2
  // start from nothing; rounds 1, 3 continue on what the previous kill left (stale partial,
  // lock file of a dead process).
  const fs::path archive = dir / "a.h5";
  int killed = 0;
  for (int round = 0; round < 4; ++round) {
    if (round % 2 == 0) {
      fs::remove(archive);
    }
    const int code = kill_during({"ingest", "--archive", archive.string(), inputs.string()});
    killed += code == -SIGKILL;
    SCOPED_TRACE("round " + std::to_string(round) + ", exit " + std::to_string(code));
    std::cout << "[ kill     ] archive holds " << check_after_kill(archive, by_sha, 1) << " of " << by_sha.size()
              << " streams\n";
  }
  EXPECT_GE(killed, 2) << "most kills should land while ingest runs";

  // One session for everything: all of it or none of it.
  const fs::path grouped = dir / "grouped.h5";
  kill_during({"ingest", "--archive", grouped.string(), "--session", "all", inputs.string()});
  const std::size_t grouped_streams = check_after_kill(grouped, by_sha, by_sha.size());
  EXPECT_TRUE(grouped_streams == 0 || grouped_streams == by_sha.size()) << grouped_streams;

  // The re-ingest completes: every file present exactly once, sessions in input order.
  const RunResult finish = run({"ingest", "--archive", archive.string(), inputs.string()});
  EXPECT_EQ(finish.code, 0) << finish.err;
  EXPECT_EQ(check_after_kill(archive, by_sha, 1), by_sha.size());
  EXPECT_EQ(io::ArchiveReader(archive.string()).session_names(), io::ArchiveReader(reference.string()).session_names());
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
}

}  // namespace
}  // namespace mv
