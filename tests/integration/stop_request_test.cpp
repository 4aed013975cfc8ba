// The stop request (jobs/signals/stop_request.hpp) in-process and deterministic: a log
// sink raises the request the moment a stage reports its first finished unit, which is
// exactly "a signal arrived after the first session". The stage must throw StopRequested
// at its next safe point, keep what was committed, leave no partial, and a rerun must do
// only the rest.

#include "jobs/signals/stop_request.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <string>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/config/config.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv::jobs {
namespace {

namespace fs = std::filesystem;
const fs::path kSample = MV_SAMPLE_DATA_DIR;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("stop_request", name); }

// Requests a stop (as SIGTERM would) when a log line contains `trigger`.
class StopOnMessage : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit StopOnMessage(std::string trigger) : trigger_(std::move(trigger)) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    if (std::string_view(message.payload.data(), message.payload.size()).find(trigger_) != std::string_view::npos) {
      request_stop(SIGTERM);
    }
  }
  void flush_() override {}

 private:
  std::string trigger_;
};

// Installs the trigger for the scope of a test and clears the request afterwards.
class ScopedTrigger {
 public:
  explicit ScopedTrigger(const std::string& trigger) : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", std::make_shared<StopOnMessage>(trigger)));
  }
  ~ScopedTrigger() {
    spdlog::set_default_logger(previous_);
    clear_stop_request();
  }

 private:
  std::shared_ptr<spdlog::logger> previous_;
};

IngestOptions two_files() {
  IngestOptions options;
  options.inputs = {(kSample / "05_01.bvh").string(), (kSample / "cmu-13_26.bvh").string()};
  options.tool_version = "motionvocab test";
  options.batch_files = 1;
  return options;
}

TEST(StopRequest, IsFalseUntilRequestedAndThrowsWithTheSignal) {
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
  EXPECT_NO_THROW(throw_if_stop_requested());
  request_stop(SIGINT);
  EXPECT_TRUE(stop_requested());
  try {
    throw_if_stop_requested();
    FAIL();
  } catch (const StopRequested& e) {
    EXPECT_EQ(e.signal(), SIGINT);
    EXPECT_EQ(e.exit_code(), 130);
    EXPECT_NE(std::string(e.what()).find("SIGINT"), std::string::npos);
  }
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
}

TEST(StopRequest, IngestKeepsTheCommittedSessionAndARerunAddsTheRest) {
  const fs::path archive = fresh_dir("ingest") / "a.h5";
  {
    ScopedTrigger trigger("added as session '05_01'");
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    EXPECT_THROW(run_ingest(two_files(), writer), StopRequested);
  }
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
  EXPECT_EQ(io::ArchiveReader(archive.string()).session_names(), (std::vector<std::string>{"05_01"}));
  io::ArchiveWriter writer(archive.string(), "motionvocab test");
  const IngestSummary rerun = run_ingest(two_files(), writer);
  EXPECT_EQ(rerun.skipped, 1);
  EXPECT_EQ(rerun.added, 1);
  EXPECT_EQ(writer.session_names(), (std::vector<std::string>{"05_01", "cmu-13_26"}));
}

TEST(StopRequest, IngestIntoOneSessionAbandonsTheWholeUncommittedSession) {
  const fs::path archive = fresh_dir("ingest_session") / "a.h5";
  {
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    IngestOptions first;
    first.inputs = {(kSample / "14_07.bvh").string()};
    first.tool_version = "motionvocab test";
    run_ingest(first, writer);
  }
  const std::string before = [&] {
    std::ifstream in(archive, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  {
    ScopedTrigger trigger("stream '05_01'");
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    IngestOptions options = two_files();
    options.session = "subject";
    EXPECT_THROW(run_ingest(options, writer), StopRequested);
  }
  std::ifstream in(archive, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
}

TEST(StopRequest, SegmentAndDeriveStopBetweenSessionsAndResume) {
  const fs::path archive = fresh_dir("stages") / "a.h5";
  io::Config config;
  {
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    run_ingest(two_files(), writer);
  }
  {
    ScopedTrigger trigger("segments over");
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    EXPECT_THROW(run_segment_stage(writer, config, {}, false), StopRequested);
  }
  EXPECT_FALSE(fs::exists(archive.string() + ".partial"));
  {
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    const StageSummary rest = run_segment_stage(writer, config, {}, false);
    EXPECT_EQ(rest.skipped, 1);  // the first session was committed before the stop
    EXPECT_EQ(rest.done, 1);
  }
  {
    ScopedTrigger trigger("primitives");
    io::ArchiveWriter writer(archive.string(), "motionvocab test");
    EXPECT_THROW(run_derive_stage(writer, config, {}, false), StopRequested);
  }
  {
    const io::ArchiveReader reader(archive.string());
    EXPECT_TRUE(reader.exists(io::layout::vocab_path("05_01")));
    EXPECT_FALSE(reader.exists(io::layout::vocab_path("cmu-13_26")));
  }
  io::ArchiveWriter writer(archive.string(), "motionvocab test");
  const StageSummary rest = run_derive_stage(writer, config, {}, false);
  EXPECT_EQ(rest.skipped, 1);
  EXPECT_EQ(rest.done, 1);
}

}  // namespace
}  // namespace mv::jobs
