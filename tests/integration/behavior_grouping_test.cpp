// derive.behavior_grouping through the CLI on 86_01: with transitions every behavior is a
// union of whole primitives (the communities of the transition graph), the summary says how
// the behaviors were grouped, and the stored parameters carry the grouping, so `evaluate
// --baselines` derives its baselines the same way, and the report names the grouping.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "io/archive/archive.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/config/config.hpp"
#include "run_binary.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(BehaviorGrouping, TransitionsGroupWholePrimitivesAndAreRecorded) {
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / "behavior_grouping";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string archive = (dir / "a.h5").string();
  const std::string sample = MV_SAMPLE_DATA_DIR;
  for (const std::vector<std::string>& step :
       {std::vector<std::string>{"ingest", "--archive", archive, "--asf", sample + "/86.asf", sample + "/86_01.amc"},
        std::vector<std::string>{"segment", "--archive", archive},
        std::vector<std::string>{"derive", "--archive", archive, "--set", "derive.sampling.samples=3", "--set",
                                 "derive.behavior_grouping=transitions"}}) {
    const test::RunResult r = test::run(step);
    ASSERT_EQ(r.code, 0) << step[0] << ": " << r.err;
  }
  const io::ArchiveReader reader(archive);
  const json summary = json::parse(reader.read_attribute<std::string>("/vocab/86_01", "summary"));
  EXPECT_EQ(summary.at("behavior_grouping"), "transitions");
  EXPECT_GT(summary.at("behavior_sequence_modularity").get<double>(), 0.0);
  const io::StoredVocabulary stored = io::read_vocabulary(reader, "86_01");
  EXPECT_EQ(io::parse_config(stored.stamp.params, "stored").derive.behavior_grouping, BehaviorGrouping::transitions);
  const Vocabulary& v = stored.vocabulary;
  std::map<int, int> behavior_of_primitive;
  for (size_t s = 0; s < v.primitive_of.size(); ++s) {
    const auto [it, fresh] = behavior_of_primitive.emplace(v.primitive_of[s], v.behavior_of[s]);
    EXPECT_EQ(it->second, v.behavior_of[s]) << "segment " << s << " of primitive " << v.primitive_of[s];
  }
  EXPECT_LT(v.behavior_count, v.primitive_count);

  const test::RunResult evaluated =
      test::run({"evaluate", "--archive", archive, "--labels", sample + "/86_01.labels.csv", "--baselines", "--json"});
  ASSERT_EQ(evaluated.code, 0) << evaluated.err;
  const json scores = json::parse(evaluated.out).at(0).at("scores");
  ASSERT_EQ(scores.size(), 3u);
  for (const json& s : scores) {
    // Behaviors that are unions of primitives are never more than the primitives.
    EXPECT_LE(s.at("behaviors").at("clusters").get<int>(), s.at("primitives").at("clusters").get<int>())
        << s.at("method");
  }

  // The report says where the behaviors came from.
  const test::RunResult reported = test::run({"report", "--archive", archive, "-o", (dir / "report").string()});
  ASSERT_EQ(reported.code, 0) << reported.err;
  const json report = json::parse(test::file_bytes(dir / "report" / "report.json"));
  EXPECT_EQ(report.at("sessions").at(0).at("behavior_grouping"), "transitions");
  EXPECT_NE(
      test::file_bytes(dir / "report" / "session-86_01.html").find("communities of the primitive transition graph"),
      std::string::npos);
}

}  // namespace
}  // namespace mv
