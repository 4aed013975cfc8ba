// The global vocabulary over every session of an archive (derive --global): segments of all
// sessions in one derivation with sequence breaks between them, under /vocab/_global, the
// method recorded and chosen by size, blockwise equal to exact through the HDF5 scratch
// file, a map from each session's primitives, and a current result skipped.

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/global_derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  std::string path;
  io::Config config;
};

/// Two real BVH takes with the same skeleton, one session each, segmented and derived per
/// session.
Fixture segmented_archive(const std::string& name) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "global_vocabulary" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  Fixture f;
  f.path = (dir / "a.h5").string();
  f.config.derive.sampling.samples = 10;
  io::ArchiveWriter writer(f.path, "motionvocab test");
  jobs::IngestOptions ingest;
  ingest.inputs = {std::string(MV_SAMPLE_DATA_DIR) + "/05_01.bvh", std::string(MV_SAMPLE_DATA_DIR) + "/14_07.bvh"};
  ingest.tool_version = "motionvocab test";
  jobs::run_ingest(ingest, writer);
  jobs::run_segment_stage(writer, f.config, {}, false);
  jobs::run_derive_stage(writer, f.config, {}, false);
  return f;
}

std::vector<std::int32_t> ints(const io::ArchiveReader& r, const std::string& path) {
  return r.read_array<std::int32_t>(path).values;
}

TEST(GlobalVocabulary, AllSessionsInOneVocabularyWithMapsAndTheMethodRecorded) {
  Fixture f = segmented_archive("methods");
  const std::string root = io::layout::vocab_path(jobs::kGlobalVocabulary);
  std::vector<std::int32_t> exact_labels;
  // Both ST-Isomap passes go through the global method (the default regimes embed by PCA).
  f.config.derive.behavior_grouping = BehaviorGrouping::second_pass;
  for (const char* method : {"exact", "blockwise", "landmark"}) {
    f.config.global.method = *geodesic_method_from_string(method);
    f.config.global.landmarks = 20;
    {
      io::ArchiveWriter writer(f.path, "motionvocab test");
      const jobs::StageSummary s = jobs::run_global_derive_stage(writer, f.config, true);
      ASSERT_EQ(s.done, 1) << (s.failures.empty() ? "" : s.failures.front());
    }
    const io::ArchiveReader r(f.path);
    EXPECT_EQ(r.read_attribute<std::string>(root, "primitive_method"), method);
    EXPECT_EQ(r.read_attribute<std::string>(root, "behavior_method"), method);
    const std::vector<std::string> sessions = r.read_strings(root + "/session_names");
    const std::vector<std::int32_t> session_of = ints(r, root + "/segment_session");
    const std::vector<std::int32_t> labels = ints(r, root + "/primitive_of");
    ASSERT_EQ(session_of.size(), labels.size());
    // Segments of every session, in archive order, as many as each session's own vocabulary.
    size_t at = 0;
    for (size_t s = 0; s < sessions.size(); ++s) {
      const std::vector<std::int32_t> own = ints(r, io::layout::vocab_path(sessions[s]) + "/primitive_of");
      for (size_t i = 0; i < own.size(); ++i, ++at) ASSERT_EQ(session_of[at], static_cast<std::int32_t>(s));
      // The map: one global primitive per session primitive, holding most of its segments.
      const std::vector<std::int32_t> map = ints(r, root + "/session_map/" + sessions[s] + "/global_primitive");
      const int own_count = *std::max_element(own.begin(), own.end()) + 1;
      ASSERT_EQ(static_cast<int>(map.size()), own_count);
      for (int p = 0; p < own_count; ++p) {
        std::map<int, int> votes;
        for (size_t i = 0; i < own.size(); ++i) {
          if (own[i] == p) ++votes[labels[at - own.size() + i]];
        }
        int best = -1, most = 0;
        for (const auto& [g, n] : votes) {
          if (n > most) best = g, most = n;
        }
        EXPECT_EQ(map[p], best) << sessions[s] << " primitive " << p;
      }
    }
    EXPECT_EQ(at, labels.size());
    EXPECT_EQ(sessions.size(), 2u);
    // Sequence breaks between sessions: the global stream index changes at every session start.
    const std::vector<std::int32_t> stream = ints(r, root + "/segment_stream");
    for (size_t i = 1; i < stream.size(); ++i) {
      if (session_of[i] != session_of[i - 1]) {
        EXPECT_NE(stream[i], stream[i - 1]);
      }
    }
    if (std::string(method) == "exact") exact_labels = labels;
    // Blockwise is the exact embedding through the HDF5 scratch file: the same primitives.
    if (std::string(method) == "blockwise") {
      EXPECT_EQ(labels, exact_labels);
    }
    EXPECT_FALSE(fs::exists(f.path + ".geodesics-primitives.h5"));  // scratch removed
  }
}

TEST(GlobalVocabulary, MethodChosenBySizeAndCurrentResultSkipped) {
  Fixture f = segmented_archive("auto");
  f.config.global.method = GeodesicMethod::automatic;
  f.config.global.exact_max_points = 10;  // every real session set is larger
  f.config.global.blockwise_max_points = 100000;
  const std::string root = io::layout::vocab_path(jobs::kGlobalVocabulary);
  {
    io::ArchiveWriter writer(f.path, "motionvocab test");
    EXPECT_EQ(jobs::run_global_derive_stage(writer, f.config, false).done, 1);
    EXPECT_EQ(jobs::run_global_derive_stage(writer, f.config, false).skipped, 1);
  }
  EXPECT_EQ(io::ArchiveReader(f.path).read_attribute<std::string>(root, "primitive_method"), "blockwise");
  // The default behaviors are regimes, embedded by PCA: no geodesics to choose a method for.
  EXPECT_EQ(io::ArchiveReader(f.path).read_attribute<std::string>(root, "behavior_method"), "pca");
  f.config.global.blockwise_max_points = 10;
  f.config.global.landmarks = 20;
  {
    io::ArchiveWriter writer(f.path, "motionvocab test");
    EXPECT_EQ(jobs::run_global_derive_stage(writer, f.config, false).done, 1);  // parameters changed
  }
  const io::ArchiveReader r(f.path);
  EXPECT_EQ(r.read_attribute<std::string>(root, "primitive_method"), "landmark");
  EXPECT_EQ(r.read_attribute<std::int64_t>(root, "landmarks"), 20);
}

}  // namespace
}  // namespace mv
