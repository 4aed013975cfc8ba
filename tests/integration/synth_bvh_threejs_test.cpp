// `motionvocab synth` end to end, with an independent parser: a small archive from the
// sample data (86_01.amc, cmu-13_26.bvh) is ingested, segmented and derived by the real
// binary, one stream per behavior is synthesised, and each BVH must load both with our
// reader and with three.js's BVHLoader (tests/js/load_bvh.mjs under Node). Expected joints
// and End Sites come from the source files' own text (ROOT/JOINT/End Site tokens; the
// ASF's :hierarchy), expected frames from the JSON record written beside each BVH.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/bvh.hpp"
#include "io/motion/motion_file.hpp"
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
const fs::path kDir = fs::path(MV_TEST_TMP_DIR) / "synth_bvh";
constexpr int kFrames = 300;
constexpr double kFps = 30.0;

// Joint names and End Site count of a skeleton, read from the source file's text only.
struct SourceSkeleton {
  std::vector<std::string> joints;
  int end_sites = 0;
};

// BVH: every ROOT/JOINT token names a joint (in file order); every "End Site" is one.
SourceSkeleton bvh_source_skeleton(const fs::path& path) {
  std::istringstream in(file_bytes(path));
  SourceSkeleton out;
  std::string token, previous;
  while (in >> token && token != "MOTION") {
    if (previous == "ROOT" || previous == "JOINT") out.joints.push_back(token);
    if (previous == "End" && token == "Site") ++out.end_sites;
    previous = token;
  }
  return out;
}

// ASF: the root plus every child named in :hierarchy; a child that never heads a
// hierarchy line is a leaf bone, whose tip is an End Site.
SourceSkeleton asf_source_skeleton(const fs::path& path) {
  std::istringstream in(file_bytes(path));
  std::string line;
  while (std::getline(in, line) && line.rfind(":hierarchy", 0) != 0) {
  }
  std::set<std::string> parents, children;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string parent, child;
    if (!(words >> parent) || parent == "begin") continue;
    if (parent == "end") break;
    parents.insert(parent);
    while (words >> child) children.insert(child);
  }
  SourceSkeleton out;
  out.joints.push_back("root");
  for (const std::string& child : children) {
    out.joints.push_back(child);
    out.end_sites += !parents.contains(child);
  }
  return out;
}

struct Session {
  std::string name;
  SourceSkeleton source;
  bool joint_order_as_source;  // BVH keeps the file's depth-first order; ASF bones are reordered
};

std::vector<Session> sessions() {
  return {{"86_01", asf_source_skeleton(kSample / "86.asf"), false},
          {"cmu-13_26", bvh_source_skeleton(kSample / "cmu-13_26.bvh"), true}};
}

// The synthesised files of one --every-behavior run: path relative to the run's directory -> bytes.
std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = file_bytes(entry.path());
  }
  return files;
}

// Runs a shell command; exit code and stdout.
std::pair<int, std::string> shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string out;
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The archive and three synth runs: seed 7 twice (a, b), seed 8 once (c).
void build_archive_and_synthesise() {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string archive = (kDir / "a.h5").string();
  const std::vector<std::vector<std::string>> pipeline = {
      {"ingest", "--archive", archive, (kSample / "86_01.amc").string(), (kSample / "cmu-13_26.bvh").string()},
      {"segment", "--archive", archive},
      {"derive", "--archive", archive, "--set", "derive.sampling.samples=40"}};
  for (const auto& args : pipeline) {
    const RunResult r = run(args);
    ASSERT_EQ(r.code, 0) << args[0] << ": " << r.err;
  }
  for (const auto& [run_name, seed] :
       std::vector<std::pair<std::string, std::string>>{{"a", "7"}, {"b", "7"}, {"c", "8"}}) {
    for (const Session& session : sessions()) {
      const RunResult r =
          run({"synth", "--archive", archive, "--session", session.name, "--every-behavior", "--frames",
               std::to_string(kFrames), "--fps", "30", "--seed", seed, "-o", (kDir / run_name).string()});
      ASSERT_EQ(r.code, 0) << session.name << ": " << r.err;
    }
  }
}

// The BVH files of run `a` for a session, with their JSON records.
std::vector<std::pair<fs::path, json>> streams(const std::string& session) {
  std::vector<std::pair<fs::path, json>> out;
  for (const auto& entry : fs::directory_iterator(kDir / "a" / session)) {
    if (entry.path().extension() != ".bvh") continue;
    fs::path record = entry.path();
    out.emplace_back(entry.path(), json::parse(file_bytes(record.replace_extension(".json"))));
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return out;
}

TEST(SynthBvh, SourceSkeletonsAreTheCmuFigure) {
  // Both sample sessions are the CMU skeleton: 31 joints (root + 30 bones), 7 leaves.
  for (const Session& session : sessions()) {
    EXPECT_EQ(session.source.joints.size(), 31u) << session.name;
    EXPECT_EQ(session.source.end_sites, 7) << session.name;
  }
}

void check_our_reader_loads_every_stream() {
  for (const Session& session : sessions()) {
    const auto files = streams(session.name);
    ASSERT_FALSE(files.empty()) << session.name;
    for (const auto& [bvh, record] : files) {
      SCOPED_TRACE(bvh.string());
      const Motion motion = io::read_bvh(bvh.string());
      EXPECT_EQ(motion.frame_count(), record["frames"].get<int>());
      EXPECT_NEAR(motion.frame_time_s, 1.0 / kFps, 1e-12);
      std::vector<std::string> names;
      int end_sites = 0;
      for (const Joint& joint : motion.skeleton.joints) {
        names.push_back(joint.name);
        end_sites += joint.end_site.has_value();
      }
      EXPECT_EQ(end_sites, session.source.end_sites);
      std::vector<std::string> expected = session.source.joints;
      if (!session.joint_order_as_source) {
        std::sort(names.begin(), names.end());
        std::sort(expected.begin(), expected.end());
      }
      EXPECT_EQ(names, expected);
    }
  }
}

void check_three_js_loads_every_stream() {
  for (const Session& session : sessions()) {
    for (const auto& [bvh, record] : streams(session.name)) {
      SCOPED_TRACE(bvh.string());
      const auto [code, out] = shell("node '" + (kJs / "load_bvh.mjs").string() + "' '" + bvh.string() + "'");
      ASSERT_EQ(code, 0) << out;
      const json loaded = json::parse(out);
      // three.js makes a bone of every End Site too (named "ENDSITE").
      EXPECT_EQ(loaded["bones"].get<std::size_t>(), session.source.joints.size() + session.source.end_sites);
      EXPECT_EQ(loaded["endSites"].get<int>(), session.source.end_sites);
      EXPECT_EQ(loaded["frames"].get<int>(), record["frames"].get<int>());
      EXPECT_NEAR(loaded["frameTime"].get<double>(), 1.0 / kFps, 1e-6);  // float32 key times
      std::vector<std::string> names;
      for (const json& name : loaded["boneNames"]) {
        if (name != "ENDSITE") names.push_back(name);
      }
      // The same joints in the same order as our reader sees them.
      std::vector<std::string> ours;
      for (const Joint& joint : io::read_bvh(bvh.string()).skeleton.joints) ours.push_back(joint.name);
      EXPECT_EQ(names, ours);
    }
  }
}

void check_seeds_decide_the_bytes() {
  const auto a = files_under(kDir / "a"), b = files_under(kDir / "b"), c = files_under(kDir / "c");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);  // every BVH and JSON byte for byte
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a, c);
  // A stream of several pieces chains several seeded draws: another seed, another stream.
  // (A one-piece stream may draw the same start sample: 40 per primitive, so it may match.)
  int multi_piece = 0;
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(c.contains(path)) << path;
    if (fs::path(path).extension() != ".bvh") continue;
    const json record = json::parse(a.at(fs::path(path).replace_extension(".json").string()));
    if (record["pieces"].size() < 2) continue;
    ++multi_piece;
    EXPECT_NE(bytes, c.at(path)) << path;
  }
  EXPECT_GT(multi_piece, 0);
}

void check_pieces_respect_hops_and_transitions() {
  for (const Session& session : sessions()) {
    for (const auto& [bvh, record] : streams(session.name)) {
      SCOPED_TRACE(bvh.string());
      const double threshold = record["hop_threshold_deg"].get<double>();
      EXPECT_DOUBLE_EQ(threshold, 5.0);  // the default
      const int frames = record["frames"].get<int>();
      EXPECT_EQ(record["requested_frames"].get<int>(), kFrames);
      if (record["stop"] == "reached_length") {
        EXPECT_EQ(frames, kFrames);
      } else {
        EXPECT_EQ(record["stop"], "no_candidates");
        EXPECT_LE(frames, kFrames);
      }
      const json& pieces = record["pieces"];
      ASSERT_FALSE(pieces.empty());
      // Pieces tile the output: contiguous from frame 0 to the last frame.
      int at = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const json& piece = pieces[i];
        EXPECT_EQ(piece["start_frame"].get<int>(), at) << "piece " << i;
        EXPECT_GT(piece["end_frame"].get<int>(), piece["start_frame"].get<int>()) << "piece " << i;
        at = piece["end_frame"].get<int>();
        EXPECT_LE(piece["seam_hop_deg"].get<double>(), threshold) << "piece " << i;
        // Observed transitions carry their probability; the other ways on say why they were taken.
        const std::string reason = piece["reason"];
        if (i == 0) {
          EXPECT_EQ(reason, "start");
        }
        if (reason == "transition") {
          EXPECT_GT(piece["transition_probability"].get<double>(), 0.0) << "piece " << i;
        }
        EXPECT_TRUE(std::set<std::string>({"start", "transition", "loop", "within_behavior", "linked_behavior",
                                           "nearest", "enter_exemplar", "cut_back"})
                        .contains(reason))
            << reason;
        EXPECT_GE(piece["transition_probability"].get<double>(), 0.0) << "piece " << i;
        EXPECT_LE(piece["transition_probability"].get<double>(), 1.0) << "piece " << i;
      }
      EXPECT_EQ(at, frames);
      EXPECT_EQ(pieces[0]["seam_hop_deg"].get<double>(), 0.0);
    }
  }
}

// How far the body (feet midpoint to head) leans from vertical in each frame, degrees.
std::vector<double> body_tilts_deg(const Motion& motion) {
  int head = -1;
  std::vector<int> feet;
  for (int j = 0; j < motion.skeleton.joint_count(); ++j) {
    std::string name = motion.skeleton.joints[static_cast<std::size_t>(j)].name;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name == "head") head = j;
    if (name.find("foot") != std::string::npos) feet.push_back(j);
  }
  std::vector<int> joints = feet;
  joints.push_back(head);
  const Eigen::MatrixXd p = joint_positions(motion, joints);
  std::vector<double> tilts;
  for (Eigen::Index f = 0; f < p.rows(); ++f) {
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < feet.size(); ++k)
      mid += p.row(f).segment(3 * static_cast<Eigen::Index>(k), 3).transpose();
    const Eigen::Vector3d body = p.row(f).tail(3).transpose() - mid / static_cast<double>(feet.size());
    tilts.push_back(std::acos(std::clamp(body.normalized().y(), -1.0, 1.0)) * 180.0 / 3.14159265358979);
  }
  return tilts;
}

// What Blender, three.js and game engines need, and a body that looks like the capture's.
void check_files_tools_read_with_a_plausible_body() {
  const std::map<std::string, fs::path> captures = {{"86_01", kSample / "86_01.amc"},
                                                    {"cmu-13_26", kSample / "cmu-13_26.bvh"}};
  for (const Session& session : sessions()) {
    const Motion capture = io::read_motion_file(captures.at(session.name).string());
    const std::vector<double> capture_tilts = body_tilts_deg(capture);
    const double capture_most = *std::max_element(capture_tilts.begin(), capture_tilts.end());
    for (const auto& [bvh, record] : streams(session.name)) {
      SCOPED_TRACE(bvh.string());
      const Motion motion = io::read_bvh(bvh.string());
      for (const Joint& joint : motion.skeleton.joints) {
        const auto rotations = std::count_if(joint.channels.begin(), joint.channels.end(), is_rotation);
        EXPECT_TRUE(rotations == 0 || rotations == 3) << joint.name << " has " << rotations << " rotation channels";
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
          if (!is_rotation(joint.channels[c])) continue;
          const auto column = motion.frames.col(joint.first_channel + static_cast<int>(c));
          EXPECT_GT(column.minCoeff(), -180.0f) << joint.name;
          EXPECT_LE(column.maxCoeff(), 180.0f) << joint.name;
        }
      }
      // As upright as the capture ever is (within 5 degrees), on every frame.
      const std::vector<double> tilts = body_tilts_deg(motion);
      EXPECT_LE(*std::max_element(tilts.begin(), tilts.end()), std::max(20.0, capture_most + 5.0));
      // The legs move (whole-body pieces), not only the upper body.
      for (const std::string leg : {"lfemur", "LeftUpLeg"}) {
        const int j = motion.skeleton.find_joint(leg);
        if (j < 0) continue;
        const int column = motion.skeleton.joints[static_cast<std::size_t>(j)].first_channel;
        const auto angles = motion.frames.middleCols(column, 3).cast<double>();
        EXPECT_GT((angles.rowwise() - angles.colwise().mean()).cwiseAbs().maxCoeff(), 2.0) << leg << " never moves";
      }
      // Seams and feet are measured against the capture.
      EXPECT_GT(record["seams"]["capture_turn_rms_p99_deg"].get<double>(), 0.0);
      EXPECT_GT(record["foot_sliding"]["capture_heights_per_s"].get<double>(), 0.0);  // the capture's feet touch the floor
      EXPECT_GE(record["steps"]["capture_max_turn_deg"].get<double>(),
                record["seams"]["max_turn_rms_deg"].get<double>());
    }
  }
}

// `-o -` writes the BVH to standard output (the same bytes as a file) and logs to stderr;
// a file synth did not write is refused without --force and kept as it was.
void check_standard_output_and_refusals() {
  const std::string archive = (kDir / "a.h5").string();
  const std::vector<std::string> request = {"synth", "--archive", archive, "--session", "86_01", "--behavior",
                                            "0",     "--frames",  "60",    "--seed",    "7"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = request;
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const fs::path file = kDir / "one.bvh";
  ASSERT_EQ(with({"-o", file.string()}).code, 0);
  const RunResult piped = with({"-o", "-"});
  ASSERT_EQ(piped.code, 0) << piped.err;
  EXPECT_EQ(piped.out, file_bytes(file));
  EXPECT_EQ(with({"-o", file.string()}).code, 0);  // its own file, with its record beside it: replaced

  const fs::path mine = kDir / "mine.bvh";
  { std::ofstream(mine) << "my own take\n"; }
  const RunResult refused = with({"-o", mine.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find(mine.string() + ": exists and was not written by synth"), std::string::npos)
      << refused.err;
  EXPECT_EQ(file_bytes(mine), "my own take\n");
  EXPECT_FALSE(fs::exists(kDir / "mine.json"));
  EXPECT_EQ(with({"-o", mine.string(), "--force"}).code, 0);
  EXPECT_EQ(file_bytes(mine), file_bytes(file));
}

// One test, so that the pipeline runs once per process (ctest runs each test in its own).
TEST(SynthBvh, StreamsLoadInOurReaderAndThreeJsAreReproducibleAndRespectTheHops) {
  ASSERT_NO_FATAL_FAILURE(build_archive_and_synthesise());
  {
    SCOPED_TRACE("our reader");
    check_our_reader_loads_every_stream();
  }
  {
    SCOPED_TRACE("seeds");
    check_seeds_decide_the_bytes();
  }
  {
    SCOPED_TRACE("pieces");
    check_pieces_respect_hops_and_transitions();
  }
  {
    SCOPED_TRACE("tools and body");
    check_files_tools_read_with_a_plausible_body();
  }
  {
    SCOPED_TRACE("standard output and refusals");
    check_standard_output_and_refusals();
  }
  // Last, as it may skip: the independent parser needs Node and tests/js/node_modules.
  if (shell("command -v node >/dev/null 2>&1").first != 0) GTEST_SKIP() << "node not found";
  if (!fs::exists(kJs / "node_modules" / "three"))
    GTEST_SKIP() << kJs / "node_modules"
                 << " missing (scripts/setup.sh installs it)";
  SCOPED_TRACE("three.js BVHLoader");
  check_three_js_loads_every_stream();
}

}  // namespace
}  // namespace mv
