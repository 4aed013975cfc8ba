// The report shows the evidence of a label-free choice: an archive of 86_01 derived with
// --auto gets a selection section with one figure per pass, and report.json carries the
// same chosen values and curves as the vocabulary's summary; derived without auto, neither.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/archive/archive.hpp"
#include "run_binary.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Ingests, segments and derives 86_01 (with `derive_flags`), then reports; returns the
/// report directory.
fs::path reported(const std::string& name, const std::vector<std::string>& derive_flags) {
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string archive = (dir / "a.h5").string();
  const std::string sample = MV_SAMPLE_DATA_DIR;
  std::vector<std::string> derive = {"derive", "--archive", archive, "--set", "derive.sampling.samples=3"};
  derive.insert(derive.end(), derive_flags.begin(), derive_flags.end());
  for (const std::vector<std::string>& step :
       {std::vector<std::string>{"ingest", "--archive", archive, "--asf", sample + "/86.asf", sample + "/86_01.amc"},
        std::vector<std::string>{"segment", "--archive", archive}, derive,
        std::vector<std::string>{"report", "--archive", archive, "-o", (dir / "report").string()}}) {
    const test::RunResult r = test::run(step);
    EXPECT_EQ(r.code, 0) << step[0] << ": " << r.err;
  }
  return dir;
}

TEST(ReportSelection, AutoVocabularyShowsItsEvidence) {
  const fs::path dir = reported("report_selection_auto", {"--auto"});
  const std::string page = test::file_bytes(dir / "report" / "session-86_01.html");
  EXPECT_NE(page.find("id=\"selection-primitives\""), std::string::npos);
  EXPECT_NE(page.find("id=\"selection-behaviors\""), std::string::npos);
  EXPECT_NE(page.find("href=\"#selection\""), std::string::npos);

  const json report = json::parse(test::file_bytes(dir / "report" / "report.json"));
  const io::ArchiveReader archive((dir / "a.h5").string());
  const json summary = json::parse(archive.read_attribute<std::string>("/vocab/86_01", "summary"));
  const json& session = report.at("sessions").at(0);
  ASSERT_TRUE(session.contains("selection"));
  for (const char* pass : {"primitives", "behaviors"}) {
    SCOPED_TRACE(pass);
    const json& shown = session.at("selection").at(pass);
    const json& stored = summary.at("selection").at(pass);
    EXPECT_EQ(shown.at("chosen_k"), stored.at("chosen_k"));
    EXPECT_EQ(shown.at("chosen_dims"), stored.at("chosen_dims"));
    EXPECT_EQ(shown.at("chosen_separation"), stored.at("chosen_separation"));
    EXPECT_EQ(shown.at("separations"), stored.at("separations"));
    EXPECT_EQ(shown.at("clusters"), stored.at("clusters"));
  }
  EXPECT_EQ(session.at("selection").at("behaviors").at("scores").at("stability"),
            summary.at("selection").at("behaviors").at("stability"));
  EXPECT_EQ(session.at("selection").at("primitives").at("scores").at("successor agreement (maximised)"),
            summary.at("selection").at("primitives").at("successor_agreement"));
  // The passes used what was chosen.
  EXPECT_EQ(summary.at("behavior_pass").at("dims"), summary.at("selection").at("behaviors").at("chosen_dims"));
  EXPECT_EQ(summary.at("primitive_pass").at("relative_separation"),
            summary.at("selection").at("primitives").at("chosen_separation"));
}

// Issue #12's sensitivity in the report: every derive parameter one step either side, the same
// steps, cluster counts and stabilities as `evaluate --sensitivity` computes with labels.
TEST(ReportSelection, SensitivityMatchesEvaluate) {
  // The paper's second pass, whose behaviors move with the primitives' parameters (regimes,
  // the default, do not depend on them).
  const fs::path dir = reported("report_sensitivity", {"--set", "derive.behavior_grouping=second_pass"});
  const std::string page = test::file_bytes(dir / "report" / "session-86_01.html");
  EXPECT_NE(page.find("id=\"sensitivity-table\""), std::string::npos);
  const json shown =
      json::parse(test::file_bytes(dir / "report" / "report.json")).at("sessions").at(0).at("sensitivity");
  const test::RunResult r =
      test::run({"evaluate", "--archive", (dir / "a.h5").string(), "--labels",
                 std::string(MV_SAMPLE_DATA_DIR) + "/86_01.labels.csv", "--sensitivity", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json evaluated = json::parse(r.out).at(0).at("sensitivity");
  ASSERT_EQ(shown.size(), evaluated.size());
  EXPECT_GE(shown.size(), 12u) << "7 parameters, two steps each where valid";
  bool moved = false;
  for (size_t i = 0; i < shown.size(); ++i) {
    SCOPED_TRACE(shown[i].dump());
    EXPECT_EQ(shown[i].at("parameter"), evaluated[i].at("parameter"));
    EXPECT_EQ(shown[i].at("value"), evaluated[i].at("value"));
    EXPECT_EQ(shown[i].at("derived_with"), evaluated[i].at("derived_with"));
    EXPECT_EQ(shown[i].at("primitives"), evaluated[i].at("primitives").at("clusters"));
    EXPECT_EQ(shown[i].at("primitive_singletons"), evaluated[i].at("primitives").at("singletons"));  // segment level
    EXPECT_EQ(shown[i].at("behaviors"), evaluated[i].at("behaviors").at("clusters"));
    EXPECT_EQ(shown[i].at("behavior_stability_ari"), evaluated[i].at("behavior_stability_ari"));
    EXPECT_EQ(shown[i].at("primitive_stability_ari"), evaluated[i].at("primitive_stability_ari"));
    moved = moved || shown[i].at("behavior_stability_ari").get<double>() < 0.99;
  }
  EXPECT_TRUE(moved) << "on 86_01 some step moves the behaviors (docs/results.md: the reading is fragile)";
}

TEST(ReportSelection, GivenParametersShowNoSelection) {
  const fs::path dir = reported("report_selection_given", {});
  const std::string page = test::file_bytes(dir / "report" / "session-86_01.html");
  EXPECT_EQ(page.find("id=\"selection-"), std::string::npos);
  const json report = json::parse(test::file_bytes(dir / "report" / "report.json"));
  EXPECT_FALSE(report.at("sessions").at(0).contains("selection"));
  EXPECT_EQ(report.at("sessions").at(0).at("behavior_grouping"), "regimes");
}

}  // namespace
}  // namespace mv
