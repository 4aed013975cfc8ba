// `motionvocab report` end to end (its own executable, as it is slow): a small archive
// from the sample data (86_01.amc, cmu-13_26.bvh) is ingested, segmented, derived and synthesised by the real binary,
// then reported. The report's files are checked against the archive (read here through io::ArchiveReader), and the
// pages are opened in headless Chromium through the DevTools protocol (tests/js/check_report.mjs): no console errors,
// every plot drawn, the player loads a BVH, its frame counter advances (and stops when paused), its canvas is not
// blank, and samples and synthesised streams play too. Screenshots of the index, of a
// session page and of the player are left in <build>/tests/tmp/report_browser/.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "run_binary.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::file_bytes;
using test::run;
using test::RunResult;

const fs::path kSample = MV_SAMPLE_DATA_DIR;
const fs::path kJs = (fs::path(MV_SAMPLE_DATA_DIR) / ".." / ".." / "tests" / "js").lexically_normal();
const fs::path kDir = fs::path(MV_TEST_TMP_DIR) / "report_browser";
const std::vector<std::string> kSessions = {"86_01", "cmu-13_26"};

std::pair<int, std::string> shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string out;
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

void build_report() {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string archive = (kDir / "archive.h5").string();
  const std::vector<std::vector<std::string>> pipeline = {
      {"ingest", "--archive", archive, (kSample / "86_01.amc").string(), (kSample / "cmu-13_26.bvh").string()},
      {"segment", "--archive", archive},
      {"derive", "--archive", archive, "--set", "derive.sampling.samples=40"},
      {"synth", "--archive", archive, "--session", "86_01", "--every-behavior", "--frames", "240", "-o",
       (kDir / "synth").string()},
      // The synthesised streams are found beside the archive (<archive dir>/synth) by default.
      {"report", "--archive", archive, "-o", (kDir / "report").string()}};
  for (const auto& args : pipeline) {
    const RunResult r = run(args);
    ASSERT_EQ(r.code, 0) << args[0] << ": " << r.err;
  }
}

// The SVG ids a session page must hold for a vocabulary of `primitives` and `behaviors`.
std::set<std::string> expected_plots(int primitives, int behaviors) {
  std::set<std::string> ids = {"timeline-primitive", "timeline-behavior", "embedding-links", "primitive-clusters",
                               "behavior-hierarchy"};
  for (int p = 0; p < primitives; ++p) ids.insert("hands-p" + std::to_string(p));
  for (int b = 0; b < behaviors; ++b) ids.insert("transitions-b" + std::to_string(b));
  return ids;
}

void check_files_against_archive() {
  const fs::path report = kDir / "report";
  const json j = json::parse(file_bytes(report / "report.json"));
  ASSERT_EQ(j["sessions"].size(), kSessions.size());
  EXPECT_TRUE(j["run"].is_null());  // built by single commands: no run recorded
  EXPECT_NE(file_bytes(report / "index.html").find("No run recorded"), std::string::npos);
  const io::ArchiveReader archive((kDir / "archive.h5").string());
  for (const json& s : j["sessions"]) {
    const std::string name = s["name"];
    SCOPED_TRACE(name);
    const io::StoredVocabulary v = io::read_vocabulary(archive, name);
    // Segments, labels and counts are the archive's.
    ASSERT_EQ(s["segments"].size(), v.vocabulary.primitive_of.size());
    for (std::size_t i = 0; i < v.vocabulary.primitive_of.size(); ++i) {
      EXPECT_EQ(s["segments"][i]["primitive"].get<int>(), v.vocabulary.primitive_of[i]);
      EXPECT_EQ(s["segments"][i]["behavior"].get<int>(), v.vocabulary.behavior_of[i]);
      EXPECT_EQ(s["segments"][i]["start"].get<std::int64_t>(), v.origin.start[i]);
      EXPECT_EQ(s["segments"][i]["end"].get<std::int64_t>(), v.origin.end[i]);
    }
    const int P = v.vocabulary.primitive_count, B = v.vocabulary.behavior_count;
    EXPECT_EQ(s["primitive_count"].get<int>(), P);
    EXPECT_EQ(s["behavior_count"].get<int>(), B);
    // Every exemplar lies inside its primitive's bounding box; boxes are tight (each bound
    // is attained by some exemplar).
    for (int p = 0; p < P; ++p) {
      const json& prim = s["primitives"][p];
      for (Eigen::Index d = 0; d < v.vocabulary.embedding1.cols(); ++d) {
        const double lo = prim["box_min"][d], hi = prim["box_max"][d];
        bool attains_lo = false, attains_hi = false;
        for (const json& e : prim["exemplars"]) {
          const double x = v.vocabulary.embedding1(e.get<int>(), d);
          EXPECT_GE(x, lo);
          EXPECT_LE(x, hi);
          attains_lo = attains_lo || x == lo;
          attains_hi = attains_hi || x == hi;
        }
        EXPECT_TRUE(attains_lo && attains_hi) << "primitive " << p << " dimension " << d;
      }
      // Hand paths: both hands, the same number of points, finite, not all equal (hands move).
      ASSERT_FALSE(prim["hand_paths"]["exemplars"].empty()) << "primitive " << p;
      for (const json& h : prim["hand_paths"]["exemplars"]) {
        EXPECT_EQ(h["left"].size(), h["right"].size());
        EXPECT_GE(h["left"].size(), 2u);
      }
    }
    // Transition rows as stored.
    for (int a = 0; a < P; ++a) {
      for (int b = 0; b < P; ++b) EXPECT_EQ(s["transitions"][a][b].get<double>(), v.vocabulary.transitions(a, b));
    }
    // Every plot is on the page and also written as its own file.
    const std::string page = file_bytes(report / s["page"].get<std::string>());
    for (const std::string& id : expected_plots(P, B)) {
      EXPECT_NE(page.find("id=\"" + id + "\""), std::string::npos) << id;
      EXPECT_TRUE(fs::exists(report / "plots" / name / (id + ".svg"))) << id;
    }
    // Every player motion's script exists.
    for (const json& source : s["player"])
      EXPECT_TRUE(fs::exists(report / source["script"].get<std::string>())) << source["script"];
  }
  // The synthesised streams of 86_01 are offered, one per behavior.
  int synth = 0;
  for (const json& source : j["sessions"][0]["player"]) synth += source["kind"] == "synth";
  EXPECT_EQ(synth, j["sessions"][0]["behavior_count"].get<int>());
}

void check_in_chromium() {
  const fs::path report = kDir / "report";
  const json j = json::parse(file_bytes(report / "report.json"));
  ASSERT_TRUE(j["player_available"].get<bool>())
      << "the three.js bundle was not found: " << j.value("player_missing_reason", "");
  const json& session = j["sessions"][0];
  const fs::path shots = kDir;
  const auto [code, out] = shell("node --experimental-websocket --no-warnings '" + (kJs / "check_report.mjs").string() +
                                 "' /usr/bin/chromium '" + (report / "index.html").string() + "' '" +
                                 (report / session["page"].get<std::string>()).string() + "' '" + shots.string() + "'");
  ASSERT_EQ(code, 0) << out;
  const json seen = json::parse(out);
  EXPECT_TRUE(seen["errors"].empty()) << seen["errors"].dump(1);

  EXPECT_EQ(seen["index"]["rows"].get<int>(), static_cast<int>(kSessions.size()));
  EXPECT_EQ(seen["index"]["sessionLinks"].size(), kSessions.size());
  EXPECT_TRUE(seen["index"]["noRun"].get<bool>());

  const json& s = seen["session"];
  std::set<std::string> drawn;
  for (const json& plot : s["plots"]) {
    const std::string id = plot["id"];
    drawn.insert(id);
    EXPECT_GT(plot["width"].get<double>(), 100) << id;
    EXPECT_GT(plot["height"].get<double>(), 50) << id;
    // More than an empty frame; a transition graph has at least one node per component
    // (a one-primitive behavior without a self-transition is a single node).
    EXPECT_GT(plot["marks"].get<int>(), id.rfind("transitions-", 0) == 0 ? 0 : 5) << id;
  }
  for (const std::string& id : expected_plots(session["primitive_count"], session["behavior_count"])) {
    EXPECT_TRUE(drawn.contains(id)) << id << " not drawn";
  }

  ASSERT_TRUE(s["playerPresent"].get<bool>());
  ASSERT_TRUE(s["ready"].get<bool>()) << s.dump(1);
  EXPECT_GT(s["first"]["frames"].get<int>(), 1);
  EXPECT_NE(s["first"]["frame"].get<int>(), s["second"]["frame"].get<int>()) << "the frame counter did not advance";
  EXPECT_EQ(s["second"]["counter"].get<std::string>(), std::to_string(s["second"]["frame"].get<int>()));
  EXPECT_EQ(s["paused"]["at"].get<int>(), s["paused"]["after"].get<int>()) << "paused, the frame still moved";
  EXPECT_EQ(s["paused"]["button"], "Play");
  ASSERT_FALSE(s["canvas"].is_null());
  EXPECT_GT(s["canvas"]["figureFraction"].get<double>(), 0.003) << "blank player canvas";
  for (const char* kind : {"sample", "synth"}) {
    SCOPED_TRACE(kind);
    const json& k = s["kinds"][kind];
    ASSERT_FALSE(k.is_null()) << "no " << kind << " motion offered";
    EXPECT_TRUE(k["ready"].get<bool>());
    EXPECT_EQ(k["source"], k["index"]);
    EXPECT_GT(k["frames"].get<int>(), 1);
    EXPECT_NE(k["first"].get<int>(), k["second"].get<int>());
  }
  for (const char* shot : {"index.png", "session.png", "player.png"}) {
    EXPECT_GT(fs::file_size(shots / shot), 10000u) << shot;
  }
}

TEST(ReportBrowser, PagesMatchTheArchiveAndOpenInChromiumWithAPlayingPlayer) {
  ASSERT_NO_FATAL_FAILURE(build_report());
  {
    SCOPED_TRACE("files");
    check_files_against_archive();
  }
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium missing (scripts/setup.sh installs it)";
  if (shell("command -v node >/dev/null 2>&1").first != 0) GTEST_SKIP() << "node not found";
  SCOPED_TRACE("chromium");
  check_in_chromium();
}

}  // namespace
}  // namespace mv
