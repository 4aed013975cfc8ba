// `motionvocab evaluate-segments` end to end: the real binary on 86_01 (ASF/AMC, with
// action labels). KCS against the bundled labels must reach method-notes' recall 1.00
// (6 of 6 action boundaries within 60 frames); a fixed segmentation, whose boundaries
// follow from arithmetic (10 s windows at 120 Hz: 1200, 2400, 3600), against a
// hand-written labels file gives counts computed by hand below.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "run_binary.hpp"
#include "tests/support/fresh_dir.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run;
using test::RunResult;

const fs::path kSample = MV_SAMPLE_DATA_DIR;

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("evaluate_segments", name); }

// An archive holding 86_01, segmented with the given --set overrides.
fs::path segmented_archive(const std::string& name, const std::vector<std::string>& sets) {
  const fs::path archive = fresh_dir(name) / "a.h5";
  const RunResult ingest = run({"ingest", "--archive", archive.string(), (kSample / "86_01.amc").string()});
  EXPECT_EQ(ingest.code, 0) << ingest.err;
  std::vector<std::string> args = {"segment", "--archive", archive.string()};
  for (const std::string& set : sets) {
    args.push_back("--set");
    args.push_back(set);
  }
  const RunResult segment = run(args);
  EXPECT_EQ(segment.code, 0) << segment.err;
  return archive;
}

fs::path write_labels(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Boundaries: 1190 and 1230 both lie within 60 of the detection 1200; 2000 is 400 from
// every detection; 3660 is exactly 60 from 3600; 0 and 4579 (the stream's ends) are not
// boundaries.
const char* kDesignedLabels =
    "session,start_frame,end_frame,label\n"
    "86_01,0,1190,a\n"
    "86_01,1190,1230,b\n"
    "86_01,1230,2000,c\n"
    "86_01,2000,3660,d\n"
    "86_01,3660,4579,e\n";

const std::vector<std::string> kTenSecondWindows = {"segment.method=fixed", "segment.fixed.length_s=10"};

TEST(EvaluateSegments, KcsFindsEveryActionBoundaryOf86_01) {
  const fs::path archive = segmented_archive("kcs", {});
  const RunResult result = run({"evaluate-segments", "--archive", archive.string(), "--labels",
                                (kSample / "86_01.labels.csv").string(), "--json"});
  ASSERT_EQ(result.code, 0) << result.err;
  const json model = json::parse(result.out);
  ASSERT_EQ(model["streams"].size(), 1u);
  const json& stream = model["streams"][0];
  EXPECT_EQ(stream["session"], "86_01");
  EXPECT_EQ(stream["tolerance_frames"], 60);
  // The range starts of 86_01.labels.csv other than frame 0.
  EXPECT_EQ(stream["reference_boundaries"].get<std::vector<std::int64_t>>(),
            (std::vector<std::int64_t>{550, 1150, 1980, 2500, 3200, 4065}));
  EXPECT_EQ(stream["reference"], 6);
  EXPECT_EQ(stream["reference_hits"], 6);
  EXPECT_DOUBLE_EQ(stream["recall"].get<double>(), 1.0);
  // KCS cuts finer than actions: more detections than references, so precision < 1.
  EXPECT_GT(stream["detected"].get<int>(), 6);
  EXPECT_LT(stream["precision"].get<double>(), 1.0);
  const double chance = stream["chance_recall"].get<double>();
  EXPECT_GT(chance, 0.0);
  EXPECT_LE(chance, 1.0);
  EXPECT_EQ(model["overall"]["reference_hits"], 6);
  EXPECT_EQ(model["sessions"].size(), 1u);
  std::cout << "86_01 KCS: recall " << stream["recall"] << " (" << stream["reference_hits"] << "/6), chance recall "
            << chance << ", precision " << stream["precision"] << ", detected " << stream["detected"] << "\n";

  // The text table reports the same.
  const RunResult text =
      run({"evaluate-segments", "--archive", archive.string(), "--labels", (kSample / "86_01.labels.csv").string()});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("chance_recall"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("overall"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1.000"), std::string::npos) << text.out;
}

TEST(EvaluateSegments, DesignedLabelsAgainstFixedWindowsGiveHandCountedScores) {
  const fs::path archive = segmented_archive("fixed", kTenSecondWindows);
  const fs::path labels = write_labels(archive.parent_path() / "designed.csv", kDesignedLabels);
  const RunResult result =
      run({"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(), "--json"});
  ASSERT_EQ(result.code, 0) << result.err;
  const json overall = json::parse(result.out)["overall"];
  const json stream = json::parse(result.out)["streams"][0];
  EXPECT_EQ(stream["detected_boundaries"].get<std::vector<std::int64_t>>(),
            (std::vector<std::int64_t>{1200, 2400, 3600}));
  EXPECT_EQ(stream["reference_boundaries"].get<std::vector<std::int64_t>>(),
            (std::vector<std::int64_t>{1190, 1230, 2000, 3660}));
  // Hits: 1190, 1230 (by 1200) and 3660 (by 3600) = 3 of 4. One-to-one: 1200-1190 (10)
  // before 1200-1230 (30), and 3600-3660 = 2 matches of 3 detections.
  EXPECT_EQ(overall["reference_hits"], 3);
  EXPECT_EQ(overall["matched"], 2);
  EXPECT_DOUBLE_EQ(overall["recall"].get<double>(), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(overall["matched_recall"].get<double>(), 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(overall["precision"].get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(overall["f1"].get<double>(), 2.0 * 2.0 / (3.0 + 4.0));
  // Three disjoint windows of 2 * 60 + 1 frames over 4579 motion frames.
  EXPECT_EQ(overall["covered_frames"], 3 * 121);
  EXPECT_DOUBLE_EQ(overall["chance_recall"].get<double>(), 363.0 / 4579.0);

  // 0.5 s at 120 Hz is the same 60 frames.
  const RunResult seconds = run({"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(),
                                 "--tolerance-s", "0.5", "--json"});
  ASSERT_EQ(seconds.code, 0) << seconds.err;
  EXPECT_EQ(json::parse(seconds.out)["streams"][0]["tolerance_frames"], 60);
  EXPECT_EQ(json::parse(seconds.out)["overall"], overall);

  // Within 5 frames nothing agrees.
  const RunResult tight = run(
      {"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(), "--tolerance", "5", "--json"});
  ASSERT_EQ(tight.code, 0) << tight.err;
  const json none = json::parse(tight.out)["overall"];
  EXPECT_EQ(none["reference_hits"], 0);
  EXPECT_EQ(none["matched"], 0);
  EXPECT_DOUBLE_EQ(none["precision"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(none["f1"].get<double>(), 0.0);
}

TEST(EvaluateSegments, InspectShowsSegmentCountAndLengths) {
  // 10 s windows over 4579 frames: 1200, 1200, 1200 and a 979-frame tail (kept: over half a window).
  const fs::path archive = segmented_archive("inspect", kTenSecondWindows);
  const RunResult result = run({"inspect", archive.string(), "--json"});
  ASSERT_EQ(result.code, 0) << result.err;
  const json segments = json::parse(result.out)["sessions"][0]["streams"][0]["segments"];
  EXPECT_EQ(segments["count"], 4);
  EXPECT_NEAR(segments["min_s"].get<double>(), 979.0 / 120.0, 1e-9);
  EXPECT_NEAR(segments["median_s"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(segments["max_s"].get<double>(), 10.0, 1e-9);
  const RunResult text = run({"inspect", archive.string()});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("8.16/10.00/10.00"), std::string::npos) << text.out;

  // Before segmentation there is nothing to show.
  const fs::path bare = fresh_dir("inspect_bare") / "a.h5";
  ASSERT_EQ(run({"ingest", "--archive", bare.string(), (kSample / "86_01.amc").string()}).code, 0);
  EXPECT_TRUE(
      json::parse(run({"inspect", bare.string(), "--json"}).out)["sessions"][0]["streams"][0]["segments"].is_null());
}

TEST(EvaluateSegments, UnknownStreamsAreReportedAndTheRestEvaluated) {
  const fs::path archive = segmented_archive("unknown", kTenSecondWindows);
  const fs::path labels = write_labels(archive.parent_path() / "unknown.csv",
                                       std::string(kDesignedLabels) + "nosuch,0,100,a\n86_01/other,5,10,b\n");
  const RunResult result =
      run({"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(), "--json"});
  EXPECT_EQ(result.code, 2) << result.err;
  EXPECT_NE(result.err.find("nosuch"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("86_01/other"), std::string::npos) << result.err;
  const json model = json::parse(result.out);
  EXPECT_EQ(model["unknown_labels"].size(), 2u);
  ASSERT_EQ(model["streams"].size(), 1u);
  EXPECT_EQ(model["overall"]["matched"], 2);
}

TEST(EvaluateSegments, BadUsageExitsWithOne) {
  const fs::path archive = segmented_archive("usage", kTenSecondWindows);
  const fs::path labels = write_labels(archive.parent_path() / "designed.csv", kDesignedLabels);
  EXPECT_EQ(run({"evaluate-segments", "--archive", archive.string()}).code, 1);
  EXPECT_EQ(
      run({"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(), "--tolerance", "-1"}).code,
      1);
  EXPECT_EQ(run({"evaluate-segments", "--archive", archive.string(), "--labels", labels.string(), "--tolerance", "5",
                 "--tolerance-s", "0.5"})
                .code,
            1);
  EXPECT_EQ(run({"evaluate-segments", "--archive", (archive.parent_path() / "missing.h5").string(), "--labels",
                 labels.string()})
                .code,
            1);
}

}  // namespace
}  // namespace mv
