// evaluate's sensitivity on real labelled capture (CMU 86_01): every derive parameter one
// step either side of the value the vocabulary was derived with (read from its stamp), with
// scores and stability. A behavior-pass parameter cannot move the primitives; a step that
// leaves the labels as they are gives the stored vocabulary's scores.

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <set>

#include "engine/vocab/auto_select.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/evaluate_vocabulary.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

/// An archive of 86_01, segmented and derived with `config`.
std::string derived_86_01(const std::string& name, const io::Config& config) {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "a.h5").string();
  io::ArchiveWriter writer(path, "motionvocab test");
  jobs::IngestOptions ingest;
  ingest.inputs = {std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc"};
  ingest.asf_path = std::string(MV_SAMPLE_DATA_DIR) + "/86.asf";
  ingest.tool_version = "motionvocab test";
  jobs::run_ingest(ingest, writer);
  jobs::run_segment_stage(writer, config, {}, false);
  jobs::run_derive_stage(writer, config, {}, false);
  return path;
}

TEST(EvaluateSensitivity, EachDeriveParameterOneStepEitherSide) {
  io::Config config;
  config.derive.sampling.samples = 5;
  config.derive.primitive_embedding.k = 9;  // not the default: the stamp must be what is read
  const io::ArchiveReader archive(derived_86_01("evaluate_sensitivity", config));
  const io::LabelsFile labels = io::read_labels_csv(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.labels.csv");
  // The defaults say k = 8; the vocabulary was derived with 9.
  const jobs::SessionEvaluation e = jobs::evaluate_session(archive, "86_01", labels, {.sensitivity = true});
  ASSERT_EQ(e.sensitivity.size(), 14u);
  const jobs::VocabularyScore& stored = e.scores.front();
  std::set<std::string> parameters;
  for (const jobs::SensitivityScore& s : e.sensitivity) {
    SCOPED_TRACE(s.parameter + " = " + std::to_string(s.value));
    parameters.insert(s.parameter);
    EXPECT_NE(s.value, s.base_value);
    if (s.parameter == "derive.primitive_embedding.k") {
      EXPECT_EQ(s.base_value, 9.0);
      EXPECT_TRUE(s.value == 8.0 || s.value == 10.0);
    }
    if (s.parameter.rfind("derive.behavior_", 0) == 0) {
      EXPECT_EQ(s.primitive_stability, 1.0);
      EXPECT_EQ(s.score.primitives.cluster_count, stored.primitives.cluster_count);
    }
    if (s.primitive_stability == 1.0 && s.behavior_stability == 1.0) {
      EXPECT_DOUBLE_EQ(s.score.behaviors.adjusted_rand_index, stored.behaviors.adjusted_rand_index);
    }
    EXPECT_GE(s.primitive_stability, -1.0);
    EXPECT_LE(s.primitive_stability, 1.0);
  }
  EXPECT_EQ(parameters.size(), 7u);
  const nlohmann::json j = jobs::to_json(e);
  EXPECT_EQ(j["sensitivity"].size(), 14u);
  EXPECT_EQ(j["sensitivity"][0]["derived_with"], 9.0);
}

// evaluate --sensitivity and classify read what derive.auto chose from the stored summary:
// the same values as choosing again from the same segments.
TEST(OptionsChosen, AutoChoicesReadFromTheSummaryEqualChoosingAgain) {
  io::Config config;
  config.derive.sampling.samples = 5;
  config.derive.auto_select = true;
  const io::ArchiveReader archive(derived_86_01("options_chosen", config));
  const io::StoredVocabulary stored = io::read_vocabulary(archive, "86_01");
  const VocabularyOptions base = io::parse_config(stored.stamp.params, "stamp").derive;
  ASSERT_TRUE(base.auto_select);
  const VocabularyOptions read = jobs::options_chosen(archive, "/vocab/86_01", base);
  const VocabularyOptions again = select_parameters(jobs::derive_input(archive, "86_01").segments, base).options;
  EXPECT_FALSE(read.auto_select);
  EXPECT_EQ(read.primitive_embedding.k, again.primitive_embedding.k);
  EXPECT_EQ(read.primitive_embedding.dims, again.primitive_embedding.dims);
  EXPECT_EQ(read.primitive_clustering.relative_separation, again.primitive_clustering.relative_separation);
  EXPECT_EQ(read.behavior_embedding.k, again.behavior_embedding.k);
  EXPECT_EQ(read.behavior_embedding.dims, again.behavior_embedding.dims);
  EXPECT_EQ(read.behavior_clustering.relative_separation, again.behavior_clustering.relative_separation);
}

// evaluate --baselines under the same rules: a vocabulary derived with derive.auto gets
// baselines whose own k, dimensions and separations are chosen the same way, not the
// defaults'; the command's config plays no part.
TEST(EvaluateBaselines, FollowTheVocabularysSelection) {
  io::Config config;
  config.derive.sampling.samples = 5;
  config.derive.auto_select = true;
  const io::ArchiveReader archive(derived_86_01("evaluate_baselines", config));
  const io::LabelsFile labels = io::read_labels_csv(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.labels.csv");
  const jobs::SessionEvaluation e = jobs::evaluate_session(archive, "86_01", labels, {.baselines = true});
  ASSERT_EQ(e.scores.size(), 3u);
  const SegmentSet segments = jobs::derive_input(archive, "86_01").segments;
  for (const EmbeddingMode mode : {EmbeddingMode::spatial, EmbeddingMode::pca}) {
    const jobs::VocabularyScore& baseline = e.scores[mode == EmbeddingMode::spatial ? 1 : 2];
    SCOPED_TRACE(baseline.method);
    EXPECT_EQ(baseline.method, std::string(to_string(mode)));
    VocabularyOptions automatic = config.derive;
    automatic.primitive_embedding.mode = mode;
    automatic.behavior_embedding.mode = mode;
    automatic.regimes.embedding.mode = mode;
    VocabularyOptions fixed = automatic;
    fixed.auto_select = false;
    const Vocabulary chosen = derive_vocabulary(segments, automatic);
    const Vocabulary defaults = derive_vocabulary(segments, fixed);
    std::printf("[ baselines, auto ] %s: %d primitives, %d behaviors, NMI %.3f ARI %.3f (defaults: %d, %d)\n",
                baseline.method.c_str(), baseline.primitives.cluster_count, baseline.behaviors.cluster_count,
                baseline.behaviors.normalized_mutual_information, baseline.behaviors.adjusted_rand_index,
                defaults.primitive_count, defaults.behavior_count);
    EXPECT_EQ(baseline.primitives.cluster_count, chosen.primitive_count);
    EXPECT_EQ(baseline.behaviors.cluster_count, chosen.behavior_count);
    EXPECT_TRUE(chosen.primitive_count != defaults.primitive_count || chosen.behavior_count != defaults.behavior_count);
  }
}

}  // namespace
}  // namespace mv
