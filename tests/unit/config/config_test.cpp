#include "io/config/config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "io/config/field_reader.hpp"

namespace mv::io {
namespace {

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(yaml, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsParseBackToTheDefaults) {
  const Config parsed = parse_config(default_config_yaml(), "defaults");
  const Config defaults;
  for (const char* stage : {"segment", "derive", "synth"}) {
    EXPECT_EQ(stage_parameters_yaml(parsed, stage), stage_parameters_yaml(defaults, stage)) << stage;
  }
}

TEST(Config, CommittedDefaultYamlIsThePrintedDefaults) {
  std::ifstream in(std::string(MV_CONFIGS_DIR) + "/default.yaml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), default_config_yaml())
      << "regenerate with: motionvocab config --print-defaults > configs/default.yaml";
}

TEST(Config, ValuesMapOntoTheOptionStructs) {
  const Config c = parse_config(R"(
segment:
  method: fixed
  fixed: {length_s: 1.5}
  kcs: {threshold: 0.1, threshold_unit: skeleton_units}
derive:
  primitive_embedding: {k: 12, c_atn: -1, mode: spatial}
  primitive_clustering: {relative_separation: 0.03}
  sampling: {samples: 20, seed: 77}
synth: {frames: 120}
)",
                                "x.yaml");
  EXPECT_EQ(c.segment.options.method, SegmenterKind::kFixed);
  EXPECT_DOUBLE_EQ(c.segment.options.fixed.length_s, 1.5);
  EXPECT_EQ(c.segment.options.kcs.threshold_unit, ThresholdUnit::kSkeletonUnits);
  EXPECT_EQ(c.derive.primitive_embedding.k, 12);
  EXPECT_EQ(c.derive.primitive_embedding.mode, EmbeddingMode::spatial);
  EXPECT_DOUBLE_EQ(c.derive.primitive_clustering.relative_separation, 0.03);
  EXPECT_EQ(c.derive.sampling.samples, 20);
  EXPECT_EQ(c.derive.sampling.seed, 77u);
  EXPECT_EQ(c.synth.options.frames, 120);
  EXPECT_EQ(c.derive.behavior_embedding.k, 4);  // untouched keys keep their defaults
}

// The shipped label-free config (configs/auto.yaml) turns on selection and the KCS tie
// tolerance and leaves every other key at its default.
TEST(Config, TheAutoConfigIsTheDefaultsWithSelectionTiesAndTheSecondPass) {
  const Config c = load_config(std::string(MV_CONFIGS_DIR) + "/auto.yaml");
  EXPECT_TRUE(c.derive.auto_select);
  EXPECT_DOUBLE_EQ(c.segment.options.kcs.tie_tolerance, 0.005);
  Config expected;
  expected.derive.auto_select = true;
  expected.derive.behavior_grouping = BehaviorGrouping::second_pass;
  expected.segment.options.kcs.tie_tolerance = 0.005;
  EXPECT_EQ(config_yaml(c), config_yaml(expected));
}

// configs/paper.yaml is the engine's own default derivation, the one the 86_01 reference test
// (Vocabulary86_01 in tests/unit/vocab) checks against method-notes' reading.
TEST(Config, ThePaperConfigIsTheEnginesOwnDefaults) {
  const Config c = load_config(std::string(MV_CONFIGS_DIR) + "/paper.yaml");
  Config expected;
  expected.derive = VocabularyOptions{};
  expected.synth.options = SynthesisOptions{};
  EXPECT_EQ(config_yaml(c), config_yaml(expected));
}

TEST(Config, UnknownKeysAreRejectedWithTheirPath) {
  const std::string e = error_of("derive:\n  primitive_embedding:\n    kk: 3\n");
  EXPECT_NE(e.find("test.yaml: key derive.primitive_embedding.kk: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("k,"), std::string::npos) << "lists the known keys: " << e;
  EXPECT_NE(error_of("segmnt: {}\n").find("key segmnt: unknown key"), std::string::npos);
}

TEST(Config, WrongTypesSayWhatWasExpectedAndFound) {
  EXPECT_NE(error_of("derive: {primitive_embedding: {k: eight}}")
                .find("key derive.primitive_embedding.k: expected an integer, found 'eight'"),
            std::string::npos);
  EXPECT_NE(error_of("segment: {kcs: 3}").find("key segment.kcs: expected a map of keys, found '3'"),
            std::string::npos);
  EXPECT_NE(error_of("segment: {method: kmeans}").find("expected one of kcs, fixed, manual, found 'kmeans'"),
            std::string::npos);
  EXPECT_NE(error_of("segment: {exclude_reference_pose: maybe}").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("segment: {profiles: a.yaml}").find("expected a list of strings"), std::string::npos);
}

TEST(Config, OutOfRangeValuesNameTheKeyAndTheViolatedBound) {
  const std::string e = error_of("segment:\n  kcs:\n    threshold: -0.5\n");
  EXPECT_NE(e.find("key segment.kcs.threshold: invalid value: kcs.threshold = -0.5; violated: threshold > 0"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of("derive: {sampling: {samples: 0}}").find("key derive.sampling.samples"), std::string::npos);
  EXPECT_NE(error_of("segment: {kcs: {tie_tolerance: 1}}").find("key segment.kcs.tie_tolerance: invalid value"),
            std::string::npos);
  EXPECT_NE(error_of("max_sessions_in_flight: 0").find("violated: max_sessions_in_flight >= 1"), std::string::npos);
}

TEST(Config, RegimeKeysReachTheEngineAndAreValidated) {
  const Config c = parse_config(
      "derive:\n  behavior_grouping: regimes\n  regimes:\n    embedding: {mode: st, dims: 7}\n"
      "    context_segments: 2\n    max_behaviors: 9\n    min_angle_spread_deg: 0.5\n    seed: 4\n",
      "test.yaml");
  EXPECT_EQ(c.derive.behavior_grouping, BehaviorGrouping::regimes);
  EXPECT_EQ(c.derive.regimes.embedding.mode, EmbeddingMode::st);
  EXPECT_EQ(c.derive.regimes.embedding.dims, 7);
  EXPECT_EQ(c.derive.regimes.context_segments, 2);
  EXPECT_EQ(c.derive.regimes.max_behaviors, 9);
  EXPECT_EQ(c.derive.regimes.min_angle_spread_deg, 0.5);
  EXPECT_EQ(c.derive.regimes.k_means.seed, 4u);
  const Config shipped;
  EXPECT_EQ(shipped.derive.behavior_grouping, BehaviorGrouping::regimes) << "the shipped default";
  const std::string e = error_of("derive: {regimes: {min_behaviors: 5, max_behaviors: 3}}");
  EXPECT_NE(e.find("violated: max_behaviors >= min_behaviors"), std::string::npos) << e;
  EXPECT_NE(error_of("derive: {behavior_grouping: regime}").find("derive.behavior_grouping"), std::string::npos);
}

TEST(Config, SyntaxErrorsGiveTheLine) {
  EXPECT_NE(error_of("segment:\n  kcs: [1, 2\n").find("test.yaml:"), std::string::npos);
}

TEST(Config, OverridesSetAnyKey) {
  const Config c =
      parse_config("", "empty", {"derive.primitive_embedding.k=5", "synth.fps=60", "ingest.inputs=[a, b]"});
  EXPECT_EQ(c.derive.primitive_embedding.k, 5);
  EXPECT_DOUBLE_EQ(c.synth.options.fps, 60.0);
  EXPECT_EQ(c.ingest.inputs, (std::vector<std::string>{"a", "b"}));
  EXPECT_NE(error_of("", {"derive.nope=1"}).find("key derive.nope: unknown key"), std::string::npos);
  EXPECT_NE(error_of("", {"novalue"}).find("expected key.path=value"), std::string::npos);
}

TEST(Config, KeysThatAreNotScalarsAreUnknownKeys) {  // found by config_fuzz
  EXPECT_NE(error_of("? :\n").find("key a map: unknown key"), std::string::npos) << error_of("? :\n");
  EXPECT_NE(error_of("synth:\n  ? [a]\n  : 1\n").find("key synth.a list: unknown key"), std::string::npos)
      << error_of("synth:\n  ? [a]\n  : 1\n");
}

TEST(Config, OverridesOnATopLevelThatIsNotAMapGiveTheReadersError) {  // found by config_fuzz
  EXPECT_NE(error_of("just text", {"synth.fps=60"}).find("key <top>: expected a map of keys"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]", {"synth.fps=60"}).find("key <top>: expected a map of keys"), std::string::npos);
}

TEST(Config, StageParametersChangeOnlyWithTheirStage) {
  Config a, b;
  b.synth.options.frames = 10;
  EXPECT_EQ(stage_parameters_yaml(a, "segment"), stage_parameters_yaml(b, "segment"));
  EXPECT_NE(stage_parameters_yaml(a, "synth"), stage_parameters_yaml(b, "synth"));
}

}  // namespace
}  // namespace mv::io
