// `motionvocab tune` on generated sessions (ground-truth primitive,behavior labels), as a
// user runs it: generate, ingest, segment, tune. Checks the cross-validation is honest
// (each fold's setting is the best on the other sessions, and no held-out score beats the
// best any setting reaches on that session), the config's own setting is among those
// tried, the chosen config is written and loads, and one labelled session says no
// held-out estimate is possible.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/config/config.hpp"
#include "tests/support/run_binary.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

double objective(const nlohmann::json& score) {
  return score.contains("failed") ? -1.0 : score["objective"].get<double>();
}

/// Generated, ingested and segmented once per process; its own directory per process, as
/// ctest runs each test in a process of its own, in parallel.
struct Prepared {
  fs::path dir;
  std::string archive;
  bool ok = false;
};

const Prepared& prepared() {
  static const Prepared p = [] {
    Prepared r;
    r.dir = fs::path(MV_TEST_TMP_DIR) / ("tune-" + std::to_string(getpid()));
    fs::remove_all(r.dir);
    fs::create_directories(r.dir);
    r.archive = (r.dir / "a.h5").string();
    r.ok = test::run({"--quiet", "generate", "--out", (r.dir / "gen").string(), "--sessions", "3", "--minutes", "0.75",
                      "--seed", "11"})
               .code == 0;
    for (const char* session : {"session_01", "session_02", "session_03"}) {
      r.ok = r.ok && test::run({"--quiet", "ingest", "--archive", r.archive, "--session", session,
                                (r.dir / "gen" / session).string()})
                             .code == 0;
    }
    r.ok = r.ok && test::run({"--quiet", "segment", "--archive", r.archive}).code == 0;
    return r;
  }();
  return p;
}

TEST(Tune, LeaveOneSessionOutIsHonestAndWritesTheChosenConfig) {
  const Prepared& p = prepared();
  ASSERT_TRUE(p.ok) << "generate, ingest or segment failed";
  const fs::path best = p.dir / "best.yaml";
  const test::RunResult r =
      test::run({"--quiet", "tune", "--archive", p.archive, "--labels", (p.dir / "gen" / "labels.csv").string(),
                 "--budget", "6", "--json", "-o", best.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["sessions"].size(), 3u);
  const nlohmann::json& settings = j["settings"];
  ASSERT_EQ(settings.size(), 6u);
  // Setting #0 is the config's own (the defaults here).
  const io::Config defaults;
  EXPECT_EQ(settings[0]["parameters"]["derive.primitive_embedding.k"], defaults.derive.primitive_embedding.k);
  EXPECT_EQ(settings[0]["parameters"]["derive.behavior_embedding.c_atn"], defaults.derive.behavior_embedding.c_atn);
  ASSERT_EQ(j["folds"].size(), 3u);
  for (size_t t = 0; t < 3; ++t) {
    const nlohmann::json& fold = j["folds"][t];
    const int chosen = fold["chosen_setting"];
    // Chosen without the held-out session: the best mean over the other two.
    auto mean_without = [&](size_t s) {
      double sum = 0;
      for (size_t u = 0; u < 3; ++u) {
        if (u != t) sum += objective(settings[s]["scores"][u]);
      }
      return sum / 2;
    };
    for (size_t s = 0; s < settings.size(); ++s)
      EXPECT_LE(mean_without(s), mean_without(static_cast<size_t>(chosen)) + 1e-12);
    // Its held-out score is that setting's score there, at most the best on that session.
    EXPECT_EQ(fold["held_out_score"], settings[static_cast<size_t>(chosen)]["scores"][t]);
    double best_there = -1;
    for (size_t s = 0; s < settings.size(); ++s) best_there = std::max(best_there, objective(settings[s]["scores"][t]));
    EXPECT_LE(objective(fold["held_out_score"]), best_there);
  }
  // The generated sessions are learnable: the held-out behavior NMI is well above chance.
  EXPECT_GT(j["behavior_nmi"]["held_out_mean"].get<double>(), 0.3);
  EXPECT_TRUE(j["behavior_nmi"].contains("held_out_spread"));
  EXPECT_GE(j["behavior_nmi"]["in_sample_mean"].get<double>() + 1e-12,
            j["behavior_nmi"]["held_out_mean"].get<double>() - 0.5);
  // The written config loads and holds the chosen parameters.
  const io::Config written = io::load_config(best.string());
  const nlohmann::json& chosen = j["chosen_parameters"];
  EXPECT_EQ(written.derive.primitive_embedding.k, chosen["derive.primitive_embedding.k"].get<int>());
  EXPECT_DOUBLE_EQ(written.derive.behavior_clustering.relative_separation,
                   chosen["derive.behavior_clustering.relative_separation"].get<double>());
  EXPECT_EQ(written.derive.sampling.samples, defaults.derive.sampling.samples);
}

// Issue #12: tune recovers a setting in the sessions' regime. Generated sessions repeat every
// primitive many times, so their regime is a primitive pass whose common temporal neighbours
// collapse those repeats: c_ctn large (the paper's 100). Along c_ctn alone the score (the
// mean of behavior NMI, ARI and purity - chance, derive + evaluate on these sessions) is
// 0.40 at 4, 0.44 at 12.5, 0.45 at 25, 0.49 at 100. Started from c_ctn = 4, outside it,
// with a grid of 4 steps (x/÷ 2, so up to 64), every fold must choose c_ctn >= 32 (or
// label-free selection, which rescues part of it) and score on its held-out session
// clearly above the start.
TEST(Tune, RecoversTheRegimeOfGeneratedSessionsFromAStartOutsideIt) {
  const Prepared& p = prepared();
  ASSERT_TRUE(p.ok) << "generate, ingest or segment failed";
  const fs::path start = p.dir / "no-ctn.yaml";
  // The paper's second pass, whose behaviors follow the primitive pass (regimes do not).
  std::ofstream(start) << "derive:\n  primitive_embedding: {c_ctn: 4}\n  behavior_grouping: second_pass\n";
  const test::RunResult r =
      test::run({"--quiet", "tune", "--archive", p.archive, "--labels", (p.dir / "gen" / "labels.csv").string(),
                 "--config", start.string(), "--budget", "24", "--steps", "4", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& settings = j["settings"];
  ASSERT_EQ(settings.size(), 24u);
  EXPECT_EQ(settings[0]["parameters"]["derive.primitive_embedding.c_ctn"], 4.0);
  EXPECT_EQ(settings[1]["parameters"]["derive.auto"], 1.0) << "#1 is the config's own under label-free selection";
  EXPECT_EQ(settings[2]["parameters"]["derive.behavior_grouping.transitions"], 1.0)
      << "#2 is the config's own with behaviors from the transition graph";
  auto in_regime = [](const nlohmann::json& setting) {
    return setting["parameters"]["derive.primitive_embedding.c_ctn"].get<double>() >= 32 ||
           setting["parameters"]["derive.auto"].get<double>() == 1;
  };
  double start_score = 0, held_out = 0;
  for (size_t t = 0; t < 3; ++t) start_score += objective(settings[0]["scores"][t]) / 3;
  for (const nlohmann::json& fold : j["folds"]) {
    EXPECT_TRUE(in_regime(settings[fold["chosen_setting"].get<size_t>()])) << fold;
    held_out += objective(fold["held_out_score"]) / 3;
  }
  EXPECT_TRUE(in_regime(settings[j["chosen_setting"].get<size_t>()]));
  std::printf("[ tune ] from c_ctn 4: the start scores %.3f in-sample, the folds' choices %.3f held out\n", start_score,
              held_out);
  EXPECT_GT(held_out, start_score + 0.05);
}

TEST(Tune, OneLabelledSessionSaysNoHeldOutEstimateIsPossible) {
  const Prepared& p = prepared();
  ASSERT_TRUE(p.ok) << "generate, ingest or segment failed";
  const test::RunResult r =
      test::run({"--quiet", "tune", "--archive", p.archive, "--labels", (p.dir / "gen" / "labels.csv").string(),
                 "--session", "session_02", "--budget", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("no held-out estimate is possible"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("held-out behavior NMI"), std::string::npos) << r.out;
}

TEST(Tune, LabelsThatCoverNoSessionAreAUsageError) {
  const Prepared& p = prepared();
  ASSERT_TRUE(p.ok) << "generate, ingest or segment failed";
  const fs::path labels = p.dir / "other.csv";
  std::ofstream(labels) << "session,start_frame,end_frame,label\nnot_here,0,10,walk\n";
  const test::RunResult r = test::run({"--quiet", "tune", "--archive", p.archive, "--labels", labels.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is covered by"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mv
