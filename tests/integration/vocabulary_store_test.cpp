// A vocabulary through the archive: derived from 86_01 by the stages, read back, and
// compared with the same derivation done in memory. Samples are stored as points and
// Shepard weights, not as trajectories; the reader mixes them from the streams' normalized
// segments, so a sample read back must be the very floats the engine makes, and a
// vocabulary whose streams were segmented again since must be refused, not mixed from the
// wrong segments.

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

struct Archive86_01 {
  std::string path;
  io::Config config;
};

Archive86_01 derived_archive(const std::string& name) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "vocabulary_store" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  Archive86_01 a;
  a.path = (dir / "a.h5").string();
  a.config.derive.sampling.samples = 40;
  io::ArchiveWriter writer(a.path, "motionvocab test");
  jobs::IngestOptions ingest;
  ingest.inputs = {std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc"};
  ingest.tool_version = "motionvocab test";
  EXPECT_EQ(jobs::run_ingest(ingest, writer).added, 1);
  EXPECT_EQ(jobs::run_segment_stage(writer, a.config, {}, false).failed, 0);
  EXPECT_EQ(jobs::run_derive_stage(writer, a.config, {}, false).failed, 0);
  return a;
}

TEST(VocabularyStore, SamplesReadBackAreTheEnginesSamples) {
  const Archive86_01 a = derived_archive("round_trip");
  const io::ArchiveReader reader(a.path);
  const io::StoredVocabulary stored = io::read_vocabulary(reader, "86_01");
  // The same derivation in memory, from the same stored segments.
  const jobs::DeriveInput input = jobs::derive_input(reader, "86_01");
  const Vocabulary v = derive_vocabulary(input.segments, a.config.derive);
  ASSERT_EQ(stored.vocabulary.primitive_count, v.primitive_count);
  EXPECT_FALSE(reader.exists(io::layout::vocab_path("86_01") + "/samples"));  // no trajectories stored
  int compared = 0;
  for (int p = 0; p < v.primitive_count; ++p) {
    const PrimitiveModule& mine = v.primitives[p];
    const PrimitiveModule& back = stored.vocabulary.primitives[p];
    ASSERT_EQ(back.exemplars, mine.exemplars);
    ASSERT_EQ(back.sample_count(), 40);
    EXPECT_TRUE(back.exemplar_vectors == mine.exemplar_vectors);
    EXPECT_TRUE(back.sample_weights == mine.sample_weights);
    EXPECT_TRUE(back.sample_coordinates == mine.sample_coordinates);
    for (int s = 0; s < back.sample_count(); ++s, ++compared) {
      const Eigen::MatrixXf frames = io::sample_frames(stored, p, s);
      ASSERT_EQ(frames.rows(), stored.normalized_frames);
      ASSERT_EQ(frames.cols(), static_cast<Eigen::Index>(stored.dof_names.size()));
      const Eigen::VectorXf trajectory = sample_trajectory(mine, s);
      for (Eigen::Index f = 0; f < frames.rows(); ++f) {
        ASSERT_TRUE(frames.row(f) == trajectory.segment(f * frames.cols(), frames.cols()).transpose()) << p << " " << s;
      }
    }
  }
  EXPECT_THROW(io::sample_frames(stored, v.primitive_count, 0), std::out_of_range);
  EXPECT_THROW(io::sample_frames(stored, 0, 40), std::out_of_range);
  std::printf("[ store ] %d primitives, %d samples read back identical to the engine's\n", v.primitive_count, compared);
}

TEST(VocabularyStore, RefusesAVocabularyWhoseSegmentsChanged) {
  Archive86_01 a = derived_archive("stale");
  {
    io::ArchiveWriter writer(a.path, "motionvocab test");
    a.config.segment.options.kcs.threshold *= 2.0;  // other boundaries
    ASSERT_EQ(jobs::run_segment_stage(writer, a.config, {}, false).failed, 0);
  }
  const io::ArchiveReader reader(a.path);
  try {
    io::read_vocabulary(reader, "86_01");
    FAIL() << "read a vocabulary derived from other segments";
  } catch (const io::ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("run derive again"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mv
