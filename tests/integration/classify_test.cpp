// `classify` on real capture: an archive of two CMU takes with per-session and global
// vocabularies. Classifying a take that is in the archive must give back, segment by
// segment, the primitives the archive holds for it (the extension is exact on embedded
// points); a file that cannot be read is reported and the rest still classified; the
// parameters come from the archive's stamps, not from a config; a missing vocabulary is a
// clear error.

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/classify_stage.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/global_derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

const std::string kTakeA = std::string(MV_SAMPLE_DATA_DIR) + "/05_01.bvh";
const std::string kTakeB = std::string(MV_SAMPLE_DATA_DIR) + "/14_07.bvh";

/// Ingested, segmented with a non-default KCS window (so a classifier that ignored the
/// archive's stamps would segment differently), derived per session; global when asked.
std::string archive_of_two_takes(const std::string& name, bool global) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "classify" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "a.h5").string();
  io::Config config;
  config.derive.sampling.samples = 5;
  config.segment.options.kcs.min_segment_s *= 1.5;
  io::ArchiveWriter writer(path, "motionvocab test");
  jobs::IngestOptions ingest;
  ingest.inputs = {kTakeA, kTakeB};
  ingest.tool_version = "motionvocab test";
  jobs::run_ingest(ingest, writer);
  jobs::run_segment_stage(writer, config, {}, false);
  jobs::run_derive_stage(writer, config, {}, false);
  if (global) {
    EXPECT_EQ(jobs::run_global_derive_stage(writer, config, false).done, 1);
  }
  return path;
}

std::vector<std::int32_t> ints(const io::ArchiveReader& r, const std::string& path) {
  return r.read_array<std::int32_t>(path).values;
}

TEST(Classify, ArchivedTakesGetTheirStoredPrimitivesSegmentBySegment) {
  const std::string path = archive_of_two_takes("archived", true);
  const io::ArchiveReader archive(path);
  const std::vector<std::string> sessions = archive.session_names();
  ASSERT_EQ(sessions.size(), 2u);
  for (const std::string& vocabulary : {std::string(jobs::kGlobalVocabulary), sessions[1]}) {
    SCOPED_TRACE(vocabulary);
    jobs::ClassifyRequest request;
    request.vocabulary = vocabulary;
    request.inputs = {kTakeA, std::string(MV_TEST_DATA_DIR) + "/bvh/bad_value_line_20.bvh", kTakeB};
    const jobs::ClassifyResult result = jobs::classify_files(archive, request);
    ASSERT_EQ(result.files.size(), 3u);
    EXPECT_NE(result.files[1].error.find("bad_value_line_20.bvh:20"), std::string::npos) << result.files[1].error;
    EXPECT_TRUE(result.files[1].segments.empty());

    const std::string root = io::layout::vocab_path(vocabulary);
    const std::vector<std::int32_t> labels = ints(archive, root + "/primitive_of");
    const std::vector<std::int64_t> ranges = archive.read_array<std::int64_t>(root + "/segment_range").values;
    EXPECT_EQ(result.primitive_count, static_cast<int>(archive.read_attribute<std::int64_t>(root, "primitive_count")));
    // Which archived segments each take's classification must reproduce.
    size_t first = 0;
    for (const size_t f : {size_t{0}, size_t{2}}) {
      const jobs::ClassifiedFile& file = result.files[f];
      ASSERT_TRUE(file.error.empty()) << file.error;
      if (vocabulary != jobs::kGlobalVocabulary && f == 0) continue;  // 05_01 is not in session 2's vocabulary
      ASSERT_LE(first + file.segments.size(), labels.size());
      for (size_t i = 0; i < file.segments.size(); ++i) {
        const jobs::ClassifiedSegment& s = file.segments[i];
        SCOPED_TRACE(file.input + " segment " + std::to_string(i));
        // The same boundaries as the archive's segmentation (same parameters, from the stamp).
        EXPECT_EQ(s.start, ranges[2 * (first + i)]);
        EXPECT_EQ(s.end, ranges[2 * (first + i) + 1]);
        EXPECT_EQ(s.assignment.primitive, labels[first + i]);
        EXPECT_EQ(s.nearest_rms_deg, 0.0);
        EXPECT_GT(s.assignment.confidence, 0.99);
      }
      first += file.segments.size();
    }
    EXPECT_EQ(first, labels.size());
    // 05_01 against session 2's vocabulary: new motion, so farther than an exemplar.
    if (vocabulary != jobs::kGlobalVocabulary) {
      for (const jobs::ClassifiedSegment& s : result.files[0].segments) EXPECT_GT(s.nearest_rms_deg, 0.5);
    }
    const nlohmann::json j = result.ToJson();
    EXPECT_EQ(j["files"][0]["segments"].size(), result.files[0].segments.size());
    EXPECT_TRUE(j["files"][1].contains("error"));
  }
}

TEST(Classify, WithoutAGlobalVocabularyItSaysWhatToRun) {
  const std::string path = archive_of_two_takes("no_global", false);
  const io::ArchiveReader archive(path);
  jobs::ClassifyRequest request;
  request.inputs = {kTakeA};
  try {
    jobs::classify_files(archive, request);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("derive --global"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mv
