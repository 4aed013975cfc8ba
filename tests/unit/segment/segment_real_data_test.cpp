// KCS on real CMU capture in all three skeleton conventions (data/sample/).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/segment/segmentation.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/motion_file.hpp"

namespace mv {
namespace {

const std::string kSample = MV_SAMPLE_DATA_DIR;

struct RealCase {
  std::string file;
  std::string profile;
};

SessionSegmentation segment_file(const std::string& path, std::string* profile_name = nullptr) {
  const Motion m = io::read_motion_file(path);
  const ResolvedProfile profile = resolve_profile(m.skeleton, io::builtin_profiles());
  if (profile_name) *profile_name = profile.name;
  return segment_session(std::vector<Motion>{m}, profile, SegmentOptions{});
}

TEST(SegmentRealData, EveryConventionSegmentsIntoPlausibleLengths) {
  for (const RealCase& c : {RealCase{"14_07.bvh", "daz"}, RealCase{"05_01.bvh", "daz"},
                            RealCase{"cmu-13_26.bvh", "motionbuilder"}, RealCase{"86_01.amc", "asf"}}) {
    std::string profile;
    const SessionSegmentation s = segment_file(kSample + "/" + c.file, &profile);
    EXPECT_EQ(profile, c.profile) << c.file;
    const StreamSegmentation& t = s.streams[0];
    std::vector<int> lengths;
    for (const Segment& seg : t.segments) lengths.push_back(seg.length());
    std::sort(lengths.begin(), lengths.end());
    const double fps = 120.0;
    std::printf(
        "[ real data ] %-14s profile %-13s dofs %2zu first frame %d segments %3zu length s: min %.2f median %.2f max "
        "%.2f\n",
        c.file.c_str(), profile.c_str(), s.dof_names.size(), t.first_motion_frame, t.segments.size(),
        lengths.front() / fps, lengths[lengths.size() / 2] / fps, lengths.back() / fps);
    EXPECT_GE(lengths.front(), static_cast<int>(0.25 * fps)) << c.file << ": no segment shorter than the minimum";
    const double median_s = lengths[lengths.size() / 2] / fps;
    EXPECT_GT(median_s, 0.3) << c.file;
    EXPECT_LT(median_s, 3.0) << c.file;
    // Segments tile the motion frames exactly.
    EXPECT_EQ(t.segments.front().start, t.first_motion_frame);
    for (std::size_t i = 1; i < t.segments.size(); ++i) EXPECT_EQ(t.segments[i].start, t.segments[i - 1].end);
    EXPECT_GT(t.segments.back().end, 0);
    EXPECT_EQ(t.normalized.rows(), static_cast<Eigen::Index>(t.segments.size()));
    EXPECT_EQ(t.normalized.cols(), 100 * static_cast<Eigen::Index>(s.dof_names.size()));
  }
}

TEST(SegmentRealData, ConverterReferencePosesAreExcluded) {
  EXPECT_EQ(segment_file(kSample + "/14_07.bvh").streams[0].first_motion_frame, 1);
  EXPECT_EQ(segment_file(kSample + "/cmu-13_26.bvh").streams[0].first_motion_frame, 1);
  EXPECT_EQ(segment_file(kSample + "/86_01.amc").streams[0].first_motion_frame, 0);  // AMC: no reference pose
}

TEST(SegmentRealData, AsfUsesTheUpperBodyDofsThatMove) {
  // The asf profile names method-notes' 36 upper-body DOFs; in 86_01 both clavicles hold
  // 1e-15 degrees throughout, so their 4 channels never move and are left out.
  const SessionSegmentation s = segment_file(kSample + "/86_01.amc");
  EXPECT_EQ(s.dof_names.size(), 32u);
  for (const std::string& name : s.dof_names) EXPECT_EQ(name.find("clavicle"), std::string::npos) << name;
  EXPECT_NE(std::find(s.dof_names.begin(), s.dof_names.end(), "lhumerus.Xrotation"), s.dof_names.end());
}

TEST(SegmentRealData, ActionBoundariesOf86_01HaveAKcsBoundaryWithinHalfASecond) {
  const SessionSegmentation s = segment_file(kSample + "/86_01.amc");
  std::ifstream labels(kSample + "/86_01.labels.csv");
  std::string line;
  std::getline(labels, line);  // header
  std::vector<int> action_boundaries;
  while (std::getline(labels, line)) {
    std::stringstream row(line);
    std::string session, start;
    std::getline(row, session, ',');
    std::getline(row, start, ',');
    if (std::stoi(start) > 0) action_boundaries.push_back(std::stoi(start));
  }
  ASSERT_EQ(action_boundaries.size(), 6u);
  int hits = 0;
  for (int b : action_boundaries) {
    for (const Segment& seg : s.streams[0].segments) {
      if (std::abs(seg.start - b) <= 60) {
        ++hits;
        break;
      }
    }
  }
  const double recall = static_cast<double>(hits) / action_boundaries.size();
  std::printf("[ real data ] 86_01: %zu KCS segments, action-boundary recall %.2f (%d of %zu within 60 frames)\n",
              s.streams[0].segments.size(), recall, hits, action_boundaries.size());
  EXPECT_GE(recall, 5.0 / 6.0);
}

TEST(SegmentRealData, DeterministicAcrossRuns) {
  const SessionSegmentation a = segment_file(kSample + "/cmu-13_26.bvh");
  const SessionSegmentation b = segment_file(kSample + "/cmu-13_26.bvh");
  ASSERT_EQ(a.streams[0].segments.size(), b.streams[0].segments.size());
  EXPECT_TRUE(a.streams[0].normalized == b.streams[0].normalized);
}

}  // namespace
}  // namespace mv
