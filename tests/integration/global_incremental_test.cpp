// global.incremental (jobs/stages/global_primitive_pass.hpp): the first global derive keeps
// the primitive pass's geodesics beside the archive; after a session is appended the next
// derive updates them and agrees with a full recompute; a kept file that is not the prior of
// the input is not used, and the reason is recorded.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/global_derive_stage.hpp"
#include "jobs/stages/global_primitive_pass.hpp"
#include "jobs/stages/segment_stage.hpp"
#include "tests/support/fresh_dir.hpp"
#include "tests/support/run_binary.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = io::layout::vocab_path(jobs::kGlobalVocabulary);

void ingest_and_segment(const std::string& archive, const std::string& take, const io::Config& config) {
  io::ArchiveWriter writer(archive, "motionvocab test");
  jobs::IngestOptions ingest;
  ingest.inputs = {std::string(MV_SAMPLE_DATA_DIR) + "/" + take};
  ingest.tool_version = "motionvocab test";
  jobs::run_ingest(ingest, writer);
  jobs::run_segment_stage(writer, config, {}, false);
}

void derive_global(const std::string& archive, const io::Config& config, bool force) {
  io::ArchiveWriter writer(archive, "motionvocab test");
  const jobs::StageSummary s = jobs::run_global_derive_stage(writer, config, force);
  ASSERT_EQ(s.done, 1) << (s.failures.empty() ? "" : s.failures.front());
}

std::string update_of(const std::string& archive) {
  return io::ArchiveReader(archive).read_attribute<std::string>(kRoot, "primitive_update");
}

/// A take derived, a second appended and derived again, against a full derive of the same
/// archive. `exact_max_points`: at most this many segments keep their geodesics in memory
/// (the update then runs in place), more go through the file (blockwise).
void append_agrees_with_a_full_run(const std::string& name, std::int64_t exact_max_points) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = test::fresh_dir("global_incremental", name);
  const std::string archive = (dir / "a.h5").string();
  const std::string kept = archive + ".global-geodesics.h5";
  io::Config config;
  config.derive.sampling.samples = 10;
  config.global.incremental = true;
  config.global.exact_max_points = exact_max_points;
  ingest_and_segment(archive, "14_07.bvh", config);
  derive_global(archive, config, false);
  EXPECT_EQ(update_of(archive), "full: no kept geodesics yet");
  ASSERT_TRUE(fs::exists(kept));
  EXPECT_FALSE(fs::exists(kept + ".new"));
  const Eigen::Index first_segments =
      io::read_primitive_embedding(io::ArchiveReader(archive), jobs::kGlobalVocabulary).embedding.rows();

  // Nothing appended: a forced derive recomputes (and says why).
  derive_global(archive, config, true);
  EXPECT_NE(update_of(archive).find("full: no segments were appended"), std::string::npos) << update_of(archive);

  ingest_and_segment(archive, "05_01.bvh", config);  // a small take appended, as nightly
  fs::copy_file(archive, dir / "full.h5");
  derive_global(archive, config, false);  // the input changed: not skipped
  const std::string update = update_of(archive);
  EXPECT_EQ(update.rfind("incremental: " + std::to_string(first_segments) + " of ", 0), 0u) << update;

  // The same archive derived from scratch.
  io::Config full_config = config;
  full_config.global.incremental = false;
  derive_global((dir / "full.h5").string(), full_config, false);
  const io::ArchiveReader updated(archive), full((dir / "full.h5").string());
  const io::StoredPrimitiveEmbedding a = io::read_primitive_embedding(updated, jobs::kGlobalVocabulary);
  const io::StoredPrimitiveEmbedding b = io::read_primitive_embedding(full, jobs::kGlobalVocabulary);
  ASSERT_GT(a.embedding.rows(), first_segments);
  ASSERT_EQ(a.embedding.rows(), b.embedding.rows());
  EXPECT_LT((a.embedding - b.embedding).norm() / b.embedding.norm(), 1e-6);
  EXPECT_EQ(a.primitive_of, b.primitive_of);
  EXPECT_EQ(updated.read_array<std::int32_t>(kRoot + "/behavior_of").values,
            full.read_array<std::int32_t>(kRoot + "/behavior_of").values);
  EXPECT_EQ(full.read_attribute<std::string>(kRoot, "primitive_update"), "full: global.incremental is off");

  // inspect shows it.
  const test::RunResult shown = test::run({"inspect", archive, "--json"});
  ASSERT_EQ(shown.code, 0) << shown.err;
  const nlohmann::json global = nlohmann::json::parse(shown.out)["global_vocabulary"];
  EXPECT_EQ(global["primitives"].get<std::int64_t>(), updated.read_attribute<std::int64_t>(kRoot, "primitive_count"));
  EXPECT_EQ(global["sessions"].get<int>(), 2);
  EXPECT_EQ(global["primitive_update"].get<std::string>(), update);
}

TEST(GlobalIncremental, AnAppendedSessionUpdatesTheKeptGeodesicsAndAgreesWithAFullRun) {
  const io::GlobalConfig defaults;
  append_agrees_with_a_full_run("append", defaults.exact_max_points);
}

TEST(GlobalIncremental, AnAppendUpdatesGeodesicsOnDiskToo) {
  append_agrees_with_a_full_run("append_on_disk", 10);  // every real session set is larger
}

TEST(GlobalIncremental, AKeptFileThatIsNotThePriorIsNotUsed) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = test::fresh_dir("global_incremental", "stale");
  const std::string archive = (dir / "a.h5").string();
  io::Config config;
  config.derive.sampling.samples = 10;
  config.global.incremental = true;
  ingest_and_segment(archive, "05_01.bvh", config);
  derive_global(archive, config, false);
  // Another archive's kept file in its place (a derive interrupted after the commit of a
  // different vocabulary looks the same): not the stored vocabulary's.
  const fs::path other = dir / "b.h5";
  ingest_and_segment(other.string(), "14_07.bvh", config);
  derive_global(other.string(), config, false);
  fs::copy_file(other.string() + ".global-geodesics.h5", archive + ".global-geodesics.h5",
                fs::copy_options::overwrite_existing);
  ingest_and_segment(archive, "14_07.bvh", config);
  derive_global(archive, config, false);
  EXPECT_NE(update_of(archive).find("not those of the stored vocabulary"), std::string::npos) << update_of(archive);
  // Other parameters: the kept geodesics are of another graph.
  config.derive.primitive_embedding.k = 7;
  ingest_and_segment(archive, "05_01.bvh", config);  // already there: nothing new
  derive_global(archive, config, false);
  EXPECT_EQ(update_of(archive), "full: the parameters changed since the geodesics were kept");
  // A damaged kept file: read errors are a reason, not a failure.
  std::ofstream(archive + ".global-geodesics.h5", std::ios::trunc) << "not hdf5";
  derive_global(archive, config, true);
  EXPECT_NE(update_of(archive).find("the kept file cannot be read"), std::string::npos) << update_of(archive);
}

TEST(GlobalIncremental, PrefixHashSeesRowsAndSequenceBreaks) {
  PointMatrix p(4, 2);
  p << 1, 2, 3, 4, 5, 6, 7, 8;
  const std::string base = jobs::prefix_sha256(p, {2}, 3);
  EXPECT_EQ(base, jobs::prefix_sha256(p, {2, 3}, 3));  // breaks at or after the prefix's end do not count
  EXPECT_NE(base, jobs::prefix_sha256(p, {1}, 3));
  EXPECT_NE(base, jobs::prefix_sha256(p, {2}, 2));
  PointMatrix q = p;
  q(3, 0) = 9;  // beyond the prefix
  EXPECT_EQ(base, jobs::prefix_sha256(q, {2}, 3));
  q(1, 1) = 4.000000001;
  EXPECT_NE(base, jobs::prefix_sha256(q, {2}, 3));
}

}  // namespace
}  // namespace mv
