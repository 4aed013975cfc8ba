// ASF/AMC reader: structure and values of the real CMU 86 skeleton and take, a pose
// computed by hand on a two-bone skeleton, the dof-order convention, and every kind of
// bad input the reader must reject with file:line (never crash, never hang).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/asf_amc.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {
namespace {

const std::string kSample = MV_SAMPLE_DATA_DIR;
const std::string kFixtures = std::string(MV_TEST_DATA_DIR) + "/asfamc";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

const std::string& tiny_asf() {
  static const std::string text = slurp(kFixtures + "/tiny.asf");
  return text;
}
const std::string& tiny_amc() {
  static const std::string text = slurp(kFixtures + "/tiny.amc");
  return text;
}

/// 1-based number of the first line of `text` containing `needle` (a test-side oracle for
/// the line numbers the reader reports).
long line_of(const std::string& text, std::string_view needle) {
  long line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (text.substr(start, end - start).find(needle) != std::string::npos) return line;
    start = end + 1;
    ++line;
  }
  ADD_FAILURE() << "no line contains '" << needle << "'";
  return -1;
}

/// 1-based number of the first line of `text` that is exactly `content`.
long line_is(const std::string& text, std::string_view content) {
  long line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (text.substr(start, end - start) == content) return line;
    start = end + 1;
    ++line;
  }
  ADD_FAILURE() << "no line is '" << content << "'";
  return -1;
}

long line_count(const std::string& text) {
  long lines = 0;
  for (char c : text) lines += c == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

std::string replace_once(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture has no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Runs `parse` and checks it throws ParseError at `line` with `fragment` in the message.
template <class Parse>
void expect_parse_error(Parse&& parse, long line, std::string_view fragment) {
  try {
    parse();
    ADD_FAILURE() << "no ParseError; expected one containing '" << fragment << "'";
  } catch (const ParseError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.line(), line) << what;
    const std::string where =
        line > 0 ? "test:" + std::to_string(line) + ": " : "test: ";  // no line for the whole file
    EXPECT_EQ(what.rfind(where, 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what << "\n  expected: " << fragment;
  }
}

void expect_asf_error(const std::string& asf, long line, std::string_view fragment) {
  expect_parse_error([&] { parse_asf(asf, "test"); }, line, fragment);
}

void expect_amc_error(const std::string& amc, long line, std::string_view fragment) {
  const Skeleton skeleton = parse_asf(tiny_asf(), "tiny");
  expect_parse_error([&] { parse_amc(amc, skeleton, 120.0, "test"); }, line, fragment);
}

Eigen::Matrix3d rotation(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

std::vector<ChannelType> channels(std::initializer_list<ChannelType> list) { return list; }
using enum ChannelType;

// ---------------------------------------------------------------------------------------
// The real CMU skeleton 86.asf (CRLF line ends) and take 86_01.amc.

TEST(AsfSample, JointsAreDepthFirstInHierarchyOrder) {
  const Skeleton skeleton = read_asf(kSample + "/86.asf");
  // Depth-first over 86.asf's :hierarchy, children in the order listed there.
  const std::vector<std::string> names = {
      "root",      "lhipjoint", "lfemur",   "ltibia",    "lfoot",     "ltoes",    "rhipjoint", "rfemur",
      "rtibia",    "rfoot",     "rtoes",    "lowerback", "upperback", "thorax",   "lowerneck", "upperneck",
      "head",      "lclavicle", "lhumerus", "lradius",   "lwrist",    "lhand",    "lfingers",  "lthumb",
      "rclavicle", "rhumerus",  "rradius",  "rwrist",    "rhand",     "rfingers", "rthumb"};
  ASSERT_EQ(skeleton.joint_count(), static_cast<int>(names.size()));
  for (int j = 0; j < skeleton.joint_count(); ++j) EXPECT_EQ(skeleton.joints[j].name, names[j]);
  auto parent_name = [&](std::string_view name) {
    return skeleton.joints[skeleton.joints[skeleton.find_joint(name)].parent].name;
  };
  EXPECT_EQ(skeleton.joints[0].parent, -1);
  EXPECT_EQ(parent_name("lhipjoint"), "root");
  EXPECT_EQ(parent_name("lowerback"), "root");
  EXPECT_EQ(parent_name("lclavicle"), "thorax");
  EXPECT_EQ(parent_name("rclavicle"), "thorax");
  EXPECT_EQ(parent_name("lthumb"), "lwrist");
  EXPECT_EQ(parent_name("rfingers"), "rhand");
  // 6 root dofs + the bones' dof lists in 86.asf.
  EXPECT_EQ(skeleton.channel_count(), 62);
  ASSERT_TRUE(skeleton.metres_per_unit.has_value());
  EXPECT_DOUBLE_EQ(*skeleton.metres_per_unit, 0.0254 / 0.45);
}

TEST(AsfSample, ChannelsAreTheDofListReversed) {
  const Skeleton skeleton = read_asf(kSample + "/86.asf");
  auto of = [&](std::string_view name) { return skeleton.joints[skeleton.find_joint(name)].channels; };
  // order TX TY TZ RX RY RZ: translations stay, rotations reversed (M = Rz Ry Rx).
  EXPECT_EQ(of("root"), channels({Xposition, Yposition, Zposition, Zrotation, Yrotation, Xrotation}));
  EXPECT_EQ(of("lfemur"), channels({Zrotation, Yrotation, Xrotation}));  // dof rx ry rz
  EXPECT_EQ(of("lfoot"), channels({Zrotation, Xrotation}));              // dof rx rz
  EXPECT_EQ(of("lclavicle"), channels({Zrotation, Yrotation}));          // dof ry rz
  EXPECT_EQ(of("lwrist"), channels({Yrotation}));                        // dof ry
  EXPECT_TRUE(of("lhipjoint").empty());                                  // no dof line
}

TEST(AsfSample, OffsetsAreTheParentBoneVectorsRenormalised) {
  const Skeleton skeleton = read_asf(kSample + "/86.asf");
  auto joint = [&](std::string_view name) -> const Joint& { return skeleton.joints[skeleton.find_joint(name)]; };
  EXPECT_TRUE(joint("root").offset.isZero());       // position 0 0 0
  EXPECT_TRUE(joint("lhipjoint").offset.isZero());  // children of the root start at the root
  EXPECT_TRUE(joint("lowerback").offset.isZero());
  // lfemur starts at the tip of lhipjoint: direction 0.561145 -0.797705 0.220866, length 2.46425.
  const Eigen::Vector3d lhip(0.561145, -0.797705, 0.220866);
  const Eigen::Vector3d expected = lhip / lhip.norm() * 2.46425;
  EXPECT_LT((joint("lfemur").offset - expected).norm(), 1e-12);
  EXPECT_NEAR(joint("lfemur").offset.norm(), 2.46425, 1e-12);
  // The three children of thorax all start at its tip.
  EXPECT_EQ(joint("lowerneck").offset, joint("lclavicle").offset);
  EXPECT_EQ(joint("lowerneck").offset, joint("rclavicle").offset);
  EXPECT_NEAR(joint("lowerneck").offset.norm(), 2.06975, 1e-12);
  // Leaf bones carry their own tip as the end site; inner bones do not.
  for (std::string_view leaf : {"ltoes", "rtoes", "head", "lfingers", "lthumb", "rfingers", "rthumb"}) {
    EXPECT_TRUE(joint(leaf).end_site.has_value()) << leaf;
  }
  EXPECT_FALSE(joint("lfoot").end_site.has_value());
  EXPECT_FALSE(joint("thorax").end_site.has_value());
  EXPECT_NEAR(joint("head").end_site->norm(), 1.56928, 1e-12);
  EXPECT_NEAR(joint("ltoes").end_site->z(), 1.12127, 1e-12);  // direction ~ (0 0 1)
}

TEST(AsfSample, AxisIsRzRyRxOfTheAxisLine) {
  const Skeleton skeleton = read_asf(kSample + "/86.asf");
  auto axis = [&](std::string_view name) { return skeleton.joints[skeleton.find_joint(name)].axis; };
  // lhumerus: axis 180 -30 -90 XYZ -> C = Rz(-90) Ry(-30) Rx(180).
  const Eigen::Matrix3d lhumerus = rotation(2, -90) * rotation(1, -30) * rotation(0, 180);
  EXPECT_LT((axis("lhumerus") - lhumerus).norm(), 1e-12);
  EXPECT_LT((axis("lfemur") - rotation(2, 20)).norm(), 1e-12);  // axis 0 0 20 XYZ
  EXPECT_TRUE(axis("thorax").isIdentity(1e-15));                // axis 0 0 0 XYZ
  EXPECT_TRUE(axis("root").isIdentity(1e-15));                  // orientation 0 0 0
}

TEST(AmcSample, ValuesLandInTheirChannels) {
  const Skeleton skeleton = read_asf(kSample + "/86.asf");
  const Motion motion = read_amc(kSample + "/86_01.amc", skeleton);
  ASSERT_EQ(motion.frame_count(), 4579);
  ASSERT_EQ(motion.frames.cols(), 62);
  EXPECT_DOUBLE_EQ(motion.frame_time_s, 1.0 / 120.0);
  auto value = [&](int frame, std::string_view joint, ChannelType type) {
    const Joint& j = skeleton.joints[skeleton.find_joint(joint)];
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      if (j.channels[c] == type) return motion.frames(frame, j.first_channel + static_cast<int>(c));
    }
    ADD_FAILURE() << joint << " has no channel " << to_string(type);
    return 0.0f;
  };
  // Frame 1 of the file: "root 17.3866 18.0959 0.17894 -88.1261 -87.8338 101.641".
  EXPECT_EQ(value(0, "root", Xposition), 17.3866f);
  EXPECT_EQ(value(0, "root", Yposition), 18.0959f);
  EXPECT_EQ(value(0, "root", Zposition), 0.17894f);
  EXPECT_EQ(value(0, "root", Xrotation), -88.1261f);
  EXPECT_EQ(value(0, "root", Yrotation), -87.8338f);
  EXPECT_EQ(value(0, "root", Zrotation), 101.641f);
  // "lfemur -29.1974 1.82053 -23.3363" (dof rx ry rz).
  EXPECT_EQ(value(0, "lfemur", Xrotation), -29.1974f);
  EXPECT_EQ(value(0, "lfemur", Yrotation), 1.82053f);
  EXPECT_EQ(value(0, "lfemur", Zrotation), -23.3363f);
  // "lclavicle 1.39149e-015 7.95139e-016" (dof ry rz).
  EXPECT_EQ(value(0, "lclavicle", Yrotation), 1.39149e-15f);
  EXPECT_EQ(value(0, "lclavicle", Zrotation), 7.95139e-16f);
  // Last frame: "lfoot -12.4734 -1.49065" (dof rx rz), "ltoes -17.8024".
  EXPECT_EQ(value(4578, "lfoot", Xrotation), -12.4734f);
  EXPECT_EQ(value(4578, "lfoot", Zrotation), -1.49065f);
  EXPECT_EQ(value(4578, "ltoes", Xrotation), -17.8024f);
}

TEST(AmcSample, FrameRateIsRecorded) {
  const Skeleton skeleton = parse_asf(tiny_asf(), "tiny");
  EXPECT_DOUBLE_EQ(parse_amc(tiny_amc(), skeleton, 60.0, "tiny").frame_time_s, 1.0 / 60.0);
  EXPECT_THROW(parse_amc(tiny_amc(), skeleton, 0.0, "tiny"), std::invalid_argument);
  EXPECT_THROW(parse_amc(tiny_amc(), skeleton, std::nan(""), "tiny"), std::invalid_argument);
}

TEST(AmcSample, ReadMotionFileFindsTheAsfBeside) {
  const Motion motion = read_motion_file(kFixtures + "/tiny.amc");
  EXPECT_EQ(motion.skeleton.joint_count(), 3);
  EXPECT_EQ(motion.frame_count(), 1);
}

// ---------------------------------------------------------------------------------------
// A pose computed by hand.

TEST(AsfAmcHandComputed, TwoBonePose) {
  const Skeleton skeleton = read_asf(kFixtures + "/tiny.asf");
  ASSERT_EQ(skeleton.joint_count(), 3);
  EXPECT_DOUBLE_EQ(*skeleton.metres_per_unit, 0.0254 / 0.5);  // length 0.5
  // Offsets: root = position (1 2 3); upper starts at the root; lower at upper's tip,
  // direction (2 0 0) renormalised times length 2. lower is a leaf: tip = (0 0 3)/3 * 1.
  EXPECT_EQ(skeleton.joints[0].offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(skeleton.joints[1].offset, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(skeleton.joints[2].offset, Eigen::Vector3d(2, 0, 0));
  ASSERT_TRUE(skeleton.joints[2].end_site.has_value());
  EXPECT_EQ(*skeleton.joints[2].end_site, Eigen::Vector3d(0, 0, 1));

  const Motion motion = read_amc(kFixtures + "/tiny.amc", skeleton);
  ASSERT_EQ(motion.frame_count(), 1);
  Pose pose;
  forward_kinematics(skeleton, std::span<const float>(motion.frames.row(0).data(), 9), pose);
  // By hand, with Rz90: x->y, y->-x;  Ry90: z->x, x->-z;  Rx90: y->z, z->-y.
  // root: p = (1 2 3) + (10 20 30) = (11 22 33); M = Rz(90) Ry(0) Rx(0), so G_root = Rz90.
  // upper: C = Rz90, dof rx rz = (90, 90) -> M = Rz90 Rx90.
  //   L = C M C^T = Rz90 (Rz90 Rx90 Rz90^T) = Rz90 Ry90  (Rx90 conjugated by Rz90 turns
  //   about Rz90 x = y);  G_upper = Rz90 Rz90 Ry90 = Rz180 Ry90.
  //   tip = p + G_upper (2 0 0) = p + Rz180 (0 0 -2) = (11 22 31).
  // lower: C = I, M = Rz90, G_lower = Rz180 Ry90 Rz90.
  //   tip = (11 22 31) + Rz180 Ry90 Rz90 (0 0 1) = + Rz180 Ry90 (0 0 1) = + Rz180 (1 0 0)
  //       = (11 22 31) + (-1 0 0) = (10 22 31).
  EXPECT_LT((pose.position[0] - Eigen::Vector3d(11, 22, 33)).norm(), 1e-12);
  EXPECT_LT((pose.position[1] - Eigen::Vector3d(11, 22, 33)).norm(), 1e-12);
  EXPECT_LT((pose.position[2] - Eigen::Vector3d(11, 22, 31)).norm(), 1e-12);
  EXPECT_LT((pose.end_site[2] - Eigen::Vector3d(10, 22, 31)).norm(), 1e-12);
  // Had the dofs been composed as listed (M = Rx90 Rz90), upper's tip would be at
  // p + Rz180 Rx90 (2 0 0) = (9 22 33): the order is observable here.
}

TEST(AsfAmcHandComputed, AxisOrderStringSetsTheComposition) {
  // axis 90 90 0 XYZ -> C = Ry90 Rx90 maps y -> z -> x;  ZYX -> C = Rx90 Ry90 maps y -> y -> z.
  const std::string xyz = replace_once(tiny_asf(), "axis 0 0 90 XYZ", "axis 90 90 0 XYZ");
  const std::string zyx = replace_once(tiny_asf(), "axis 0 0 90 XYZ", "axis 90 90 0 ZYX");
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  EXPECT_LT((parse_asf(xyz, "xyz").joints[1].axis * y - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((parse_asf(zyx, "zyx").joints[1].axis * y - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  // The root's orientation composes by its axis string too.
  const std::string root =
      replace_once(replace_once(tiny_asf(), "orientation 0 0 0", "orientation 90 90 0"), "axis XYZ", "axis ZYX");
  EXPECT_LT((parse_asf(root, "root").joints[0].axis * y - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
}

TEST(AsfAmcHandComputed, RadiansAreConvertedToDegrees) {
  std::string asf = replace_once(tiny_asf(), "angle deg", "angle rad");
  asf = replace_once(asf, "axis 0 0 90 XYZ", "axis 0 0 1.5707963267948966 XYZ");
  const Skeleton skeleton = parse_asf(asf, "rad");
  EXPECT_LT((skeleton.joints[1].axis - rotation(2, 90)).norm(), 1e-12);
  // AMC :RADIANS: rotation values become degrees, translations stay.
  const std::string amc = replace_once(replace_once(tiny_amc(), ":DEGREES", ":RADIANS"), "lower 90", "lower 0.5");
  const Motion motion = parse_amc(amc, skeleton, 120.0, "rad");
  EXPECT_FLOAT_EQ(motion.frames(0, 8), static_cast<float>(0.5 * 180.0 / std::numbers::pi));
  EXPECT_FLOAT_EQ(motion.frames(0, 0), 10.0f);
}

TEST(AsfAmcHandComputed, ValuesFollowTheDofList) {
  // upper's dof is `rx rz`; its channels are Zrotation Xrotation (columns 6, 7).
  const Skeleton skeleton = parse_asf(tiny_asf(), "tiny");
  const Motion motion = parse_amc(replace_once(tiny_amc(), "upper 90 90", "upper 11 22"), skeleton, 120.0, "t");
  EXPECT_EQ(motion.frames(0, 6), 22.0f);  // Zrotation <- second value (rz)
  EXPECT_EQ(motion.frames(0, 7), 11.0f);  // Xrotation <- first value (rx)
  EXPECT_EQ(motion.frames(0, 3), 90.0f);  // root Zrotation <- RZ
  EXPECT_EQ(motion.frames(0, 5), 0.0f);   // root Xrotation <- RX
}

// ---------------------------------------------------------------------------------------
// Text the reader must accept.

std::string to_crlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

void expect_same(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.joint_count(), b.joint_count());
  for (int j = 0; j < a.joint_count(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].axis, b.joints[j].axis);
  }
}

TEST(AsfAmcText, CrlfBareCrBomCommentsAndTabs) {
  const Skeleton plain = parse_asf(tiny_asf(), "plain");
  const Motion plain_motion = parse_amc(tiny_amc(), plain, 120.0, "plain");
  std::string bare_cr = tiny_asf();
  for (char& c : bare_cr) c = c == '\n' ? '\r' : c;
  std::string tabs = tiny_asf();
  for (char& c : tabs) c = c == ' ' ? '\t' : c;
  const std::string commented = replace_once(tiny_asf(), "length 2\n", "length 2  # centimetres? no: units\n");
  for (const std::string& asf : {to_crlf(tiny_asf()), "\xEF\xBB\xBF" + tiny_asf(), bare_cr, tabs, commented}) {
    expect_same(parse_asf(asf, "variant"), plain);
  }
  std::string amc_cr = tiny_amc();
  for (char& c : amc_cr) c = c == '\n' ? '\r' : c;
  const std::string amc_comments =
      replace_once(tiny_amc(), "upper 90 90\n", "# a comment line\n\t upper\t90 +90  # trailing\n\n");
  for (const std::string& amc : {to_crlf(tiny_amc()), "\xEF\xBB\xBF" + to_crlf(tiny_amc()), amc_cr, amc_comments,
                                 replace_once(tiny_amc(), "lower 90\n", "lower 90")}) {
    const Motion motion = parse_amc(amc, plain, 120.0, "variant");
    EXPECT_EQ(motion.frames, plain_motion.frames);
  }
}

TEST(AsfAmcText, BonesInAnyOrderWithinAFrame) {
  const Skeleton skeleton = parse_asf(tiny_asf(), "tiny");
  const std::string amc =
      ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 4 5 6\nupper 7 8\nlower 9\n"
      "2\nlower 19\nroot 11 12 13 14 15 16\nupper 17 18\n"
      "3\nupper 27 28\nlower 29\nroot 21 22 23 24 25 26\n";
  const Motion motion = parse_amc(amc, skeleton, 120.0, "order");
  ASSERT_EQ(motion.frame_count(), 3);
  for (int f = 0; f < 3; ++f) {
    const float base = 10.0f * static_cast<float>(f);
    // Columns: root X Y Z pos, Z Y X rot; upper Z X; lower Z.
    const std::vector<float> expected = {base + 1, base + 2, base + 3, base + 6, base + 5,
                                         base + 4, base + 8, base + 7, base + 9};
    for (int c = 0; c < 9; ++c) EXPECT_EQ(motion.frames(f, c), expected[c]) << f << "," << c;
  }
}

TEST(AsfAmcText, BoneWithoutDofsMayAppearEmpty) {
  const std::string asf = replace_once(tiny_asf(), "    dof rz\n", "");
  const Skeleton skeleton = parse_asf(asf, "nodof");
  EXPECT_TRUE(skeleton.joints[2].channels.empty());
  const Motion without = parse_amc(replace_once(tiny_amc(), "lower 90\n", ""), skeleton, 120.0, "a");
  const Motion with = parse_amc(replace_once(tiny_amc(), "lower 90\n", "lower\n"), skeleton, 120.0, "b");
  EXPECT_EQ(without.frames, with.frames);
  EXPECT_EQ(without.frames.cols(), 8);
}

// ---------------------------------------------------------------------------------------
// ASF the reader must reject.

TEST(AsfBadInput, MissingSections) {
  const std::string& asf = tiny_asf();
  const std::size_t root = asf.find(":root"), bonedata = asf.find(":bonedata"), hierarchy = asf.find(":hierarchy");
  expect_asf_error(asf.substr(0, root) + asf.substr(bonedata), 0, "no :root section");
  expect_asf_error(asf.substr(0, bonedata) + asf.substr(hierarchy), 0, "no :bonedata section");
  expect_asf_error(asf.substr(0, hierarchy), 0, "no :hierarchy section");
  expect_asf_error("", 0, "no :root section");
  const std::string no_order = replace_once(asf, "   order TX TY TZ RX RY RZ\n", "");
  expect_asf_error(no_order, line_of(no_order, ":root"), ":root has no 'order'");
}

TEST(AsfBadInput, HierarchyErrors) {
  std::string asf = replace_once(tiny_asf(), "upper lower", "upper lowr");
  expect_asf_error(asf, line_of(asf, "upper lowr"), "unknown bone 'lowr' in :hierarchy");
  asf = replace_once(tiny_asf(), "root upper", "rot upper");
  expect_asf_error(asf, line_of(asf, "rot upper"), "unknown bone 'rot'");
  // upper <-> lower: a cycle that never reaches the root.
  asf = replace_once(tiny_asf(), "root upper", "lower upper");
  expect_asf_error(asf, line_of(asf, "lower upper"), "hierarchy cycle through bone 'upper'");
  asf = replace_once(tiny_asf(), "upper lower", "lower lower");
  expect_asf_error(asf, line_of(asf, "lower lower"), "hierarchy cycle through bone 'lower'");
  asf = replace_once(tiny_asf(), "upper lower\n", "upper lower\n    root lower\n");
  expect_asf_error(asf, line_of(asf, "root lower"), "bone 'lower' has a second parent 'root'");
  asf = replace_once(tiny_asf(), "upper lower\n", "upper lower root\n");
  expect_asf_error(asf, line_of(asf, "upper lower root"), "'root' listed as a child");
  asf = replace_once(tiny_asf(), "    upper lower\n", "");
  expect_asf_error(asf, line_of(asf, "name lower"), "bone 'lower' is not in :hierarchy");
  asf = replace_once(tiny_asf(), "  begin\n    root", "    root");
  expect_asf_error(asf, line_of(asf, "root upper"), "outside begin/end");
  asf = replace_once(tiny_asf(), "upper lower\n  end\n", "upper lower\n");
  expect_asf_error(asf, line_count(asf), "file ends inside the :hierarchy block");
}

TEST(AsfBadInput, BoneErrors) {
  std::string asf = replace_once(tiny_asf(), "name lower", "name upper");
  expect_asf_error(asf, line_of(asf, "id 2") + 1, "duplicate bone name 'upper'");
  asf = replace_once(tiny_asf(), "name lower", "name root");
  expect_asf_error(asf, line_of(asf, "name root"), "a bone is named 'root'");
  asf = replace_once(tiny_asf(), "direction 2 0 0", "direction 2 0 x");
  expect_asf_error(asf, line_of(asf, "direction 2 0 x"), "bone direction value 'x' is not a number");
  asf = replace_once(tiny_asf(), "direction 2 0 0", "direction 2 0");
  expect_asf_error(asf, line_of(asf, "direction 2 0"), "has 2 values; expected 3");
  asf = replace_once(tiny_asf(), "direction 2 0 0", "direction 0 0 0");
  expect_asf_error(asf, line_of(asf, "direction 0 0 0"), "bone direction is zero");
  asf = replace_once(tiny_asf(), "length 2\n", "length nan\n");
  expect_asf_error(asf, line_of(asf, "length nan"), "is not finite");
  asf = replace_once(tiny_asf(), "length 2\n", "length inf\n");
  expect_asf_error(asf, line_of(asf, "length inf"), "is not finite");
  asf = replace_once(tiny_asf(), "length 2\n", "length -2\n");
  expect_asf_error(asf, line_of(asf, "length -2"), "violated: length >= 0");
  asf = replace_once(tiny_asf(), "axis 0 0 90 XYZ", "axis 0 0 90 XYQ");
  expect_asf_error(asf, line_of(asf, "XYQ"), "bone axis order 'XYQ'; expected a permutation of XYZ");
  asf = replace_once(tiny_asf(), "axis 0 0 90 XYZ", "axis 0 0 90 XXZ");
  expect_asf_error(asf, line_of(asf, "XXZ"), "expected a permutation of XYZ");
  asf = replace_once(tiny_asf(), "axis 0 0 90 XYZ", "axis 0 0 90");
  expect_asf_error(asf, line_of(asf, "axis 0 0 90"), "needs three angles and an order");
  asf = replace_once(tiny_asf(), "dof rx rz", "dof rx rw");
  expect_asf_error(asf, line_of(asf, "dof rx rw"), "bone dof 'rw' is not supported");
  asf = replace_once(tiny_asf(), "dof rx rz", "dof rx tx");
  expect_asf_error(asf, line_of(asf, "dof rx tx"), "bone dof 'tx' is not supported");
  asf = replace_once(tiny_asf(), "dof rx rz", "dof rx rx");
  expect_asf_error(asf, line_of(asf, "dof rx rx"), "listed twice");
  asf = replace_once(tiny_asf(), "     length 1\n", "");
  expect_asf_error(asf, line_of(asf, ":hierarchy") - 1, "has no 'length'");
  asf =
      replace_once(tiny_asf(), "    limits (-180.0 180.0)\n  end\n:hierarchy", "    limits (-180.0 180.0)\n:hierarchy");
  expect_asf_error(asf, line_of(asf, ":hierarchy"), ":hierarchy inside the bone begun at line");
  asf = replace_once(tiny_asf(), "  begin\n     id 2", "  begin\n  begin\n     id 2");
  expect_asf_error(asf, line_of(asf, "id 2") - 1, "'begin' inside the bone");
  asf = replace_once(tiny_asf(), "  begin\n     id 1", "  name stray\n  begin\n     id 1");
  expect_asf_error(asf, line_of(asf, "name stray"), "outside a bone; expected 'begin'");
}

TEST(AsfBadInput, RootAndUnitErrors) {
  std::string asf = replace_once(tiny_asf(), "order TX TY TZ RX RY RZ", "order TX TY TW RX RY RZ");
  expect_asf_error(asf, line_of(asf, "order TX"), "unknown root dof 'TW'");
  asf = replace_once(tiny_asf(), "order TX TY TZ RX RY RZ", "order TX TY TZ RX RY RX");
  expect_asf_error(asf, line_of(asf, "order TX"), "listed twice");
  asf = replace_once(tiny_asf(), "axis XYZ", "axis XY");
  expect_asf_error(asf, line_of(asf, "axis XY"), "root axis order 'XY'");
  asf = replace_once(tiny_asf(), "position 1 2 3", "position 1 2 3e999");
  expect_asf_error(asf, line_of(asf, "position 1 2"), "is out of range");
  asf = replace_once(tiny_asf(), "length 0.5", "length 0");
  expect_asf_error(asf, line_of(asf, "length 0"), "violated: length > 0");
  asf = replace_once(tiny_asf(), "angle deg", "angle grad");
  expect_asf_error(asf, line_of(asf, "angle grad"), "unknown angle unit 'grad'");
  asf = tiny_asf() + ":root\n";
  expect_asf_error(asf, line_count(asf), "second :root section");
  asf = "stray\n" + tiny_asf();
  expect_asf_error(asf, 1, "before any section");
}

// ---------------------------------------------------------------------------------------
// AMC the reader must reject.

TEST(AmcBadInput, BoneLineErrors) {
  std::string amc = replace_once(tiny_amc(), "lower 90", "lowr 90");
  expect_amc_error(amc, line_of(amc, "lowr"), "unknown bone 'lowr'; expected a bone of the ASF skeleton");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90");
  expect_amc_error(amc, line_of(amc, "upper 90"), "bone 'upper' has 1 values; expected 2");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90 90 1");
  expect_amc_error(amc, line_of(amc, "upper 90"), "bone 'upper' has 3 values; expected 2");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90 abc");
  expect_amc_error(amc, line_of(amc, "upper 90"), "value 'abc' of bone 'upper' is not a number");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90 9x0");
  expect_amc_error(amc, line_of(amc, "upper 90"), "value '9x0' of bone 'upper' is not a number");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90 1,5");
  expect_amc_error(amc, line_of(amc, "upper 90"), "value '1,5'");
  for (std::string_view bad : {"nan", "NaN", "-nan", "inf", "-Infinity"}) {
    amc = replace_once(tiny_amc(), "upper 90 90", "upper " + std::string(bad) + " 90");
    expect_amc_error(amc, line_of(amc, "upper"), "is not finite (NaN or Inf)");
  }
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 1e999 90");
  expect_amc_error(amc, line_of(amc, "upper"), "is out of range");
  amc = replace_once(tiny_amc(), "upper 90 90", "upper 90 90\nupper 90 90");
  expect_amc_error(amc, line_of(amc, "upper") + 1, "bone 'upper' appears twice in frame 1");
  amc = replace_once(tiny_amc(), "1\nroot", "root 10 20 30 0 0 90\n1\nroot");
  expect_amc_error(amc, line_of(amc, "root"), "before the first frame number");
}

TEST(AmcBadInput, FrameErrors) {
  const std::string two_frames = tiny_amc() + "2\nroot 10 20 30 0 0 90\nupper 90 90\nlower 90\n";
  ASSERT_EQ(parse_amc(two_frames, parse_asf(tiny_asf(), "t"), 120.0, "t").frame_count(), 2);
  std::string amc = replace_once(two_frames, "\n2\n", "\n3\n");
  expect_amc_error(amc, line_is(amc, "3"), "frame number 3 after 1; expected 2");
  amc = replace_once(two_frames, "\n2\n", "\n1\n");
  expect_amc_error(amc, line_of(amc, "lower") + 1, "frame number 1 after 1; expected 2");
  amc = replace_once(two_frames, "\n2\n", "\n2.5\n");
  expect_amc_error(amc, line_of(amc, "2.5"), "frame number '2.5' is not an integer");
  amc = replace_once(two_frames, "\n2\n", "\n2 root\n");
  expect_amc_error(amc, line_of(amc, "2 root"), "after frame number 2");
  amc = replace_once(two_frames, "\n2\n", "\n99999999999999999999\n");
  expect_amc_error(amc, line_of(amc, "9999"), "is not an integer");
  // A bone missing in the middle of the take is reported where its frame ends.
  amc = replace_once(two_frames, "lower 90\n2", "2");
  expect_amc_error(amc, line_is(amc, "2"), "frame 1 (line 4) has no line for bone 'lower'");
  // Truncated: the final frame lacks bones.
  amc = two_frames.substr(0, two_frames.rfind("lower"));
  expect_amc_error(amc, line_count(amc), "file ends inside frame 2 (line 8), which has no line for bone 'lower'");
  amc = two_frames.substr(0, two_frames.rfind("upper") + 3);  // "upp": a cut bone name
  expect_amc_error(amc, line_count(amc), "unknown bone 'upp'");
  amc = two_frames + ":DEGREES\n";
  expect_amc_error(amc, line_count(amc), "after the first frame");
}

TEST(AmcBadInput, ZeroFrames) {
  expect_amc_error("", 1, "no frames");
  expect_amc_error(":FULLY-SPECIFIED\n:DEGREES\n", 2, "no frames");
  expect_amc_error("\xEF\xBB\xBF# only a comment\r\n", 1, "no frames");
}

TEST(AsfAmcFiles, MissingFilesAreParseErrors) {
  try {
    read_asf("/nonexistent/x.asf");
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.asf");
    EXPECT_EQ(e.line(), 0);
  }
}

// ---------------------------------------------------------------------------------------
// Never crash, never hang: every prefix and random byte damage either parses or throws
// ParseError (any other exception, a crash or a sanitizer report fails the test).

template <class Parse>
void parse_or_parse_error(Parse&& parse, const std::string& what) {
  try {
    parse();
  } catch (const ParseError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not a ParseError: " << e.what();
  }
}

TEST(AsfAmcRobustness, EveryPrefixOfTheTinyFiles) {
  const Skeleton skeleton = parse_asf(tiny_asf(), "tiny");
  for (std::size_t n = 0; n <= tiny_asf().size(); ++n) {
    parse_or_parse_error([&] { parse_asf(std::string_view(tiny_asf()).substr(0, n), "p"); },
                         "asf prefix " + std::to_string(n));
  }
  const std::string amc = tiny_amc() + "2\nroot 10 20 30 0 0 90\nupper 90 90\nlower 90\n";
  for (std::size_t n = 0; n <= amc.size(); ++n) {
    parse_or_parse_error([&] { parse_amc(std::string_view(amc).substr(0, n), skeleton, 120.0, "p"); },
                         "amc prefix " + std::to_string(n));
  }
}

TEST(AsfAmcRobustness, RandomByteDamageToTheRealFiles) {
  const std::string asf = slurp(kSample + "/86.asf");
  const std::string amc_full = slurp(kSample + "/86_01.amc");
  const std::string amc = amc_full.substr(0, amc_full.find("\n31\r\n") + 1);  // the first 30 frames
  const Skeleton skeleton = parse_asf(asf, "86.asf");
  std::mt19937 random(86);
  const std::string alphabet = "0123456789 \t\r\n#:-+.eE\xEF\xBB\xBFxnai";
  for (int trial = 0; trial < 400; ++trial) {
    std::string damaged = trial % 2 == 0 ? asf : amc;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits && !damaged.empty(); ++e) {
      const std::size_t at = random() % damaged.size();
      switch (random() % 3) {
        case 0:
          damaged[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          damaged.erase(at, 1 + random() % 16);
          break;
        default:
          damaged.insert(at, 1, alphabet[random() % alphabet.size()]);
          break;
      }
    }
    if (trial % 2 == 0) {
      parse_or_parse_error([&] { parse_asf(damaged, "asf"); }, "asf trial " + std::to_string(trial));
    } else {
      parse_or_parse_error([&] { parse_amc(damaged, skeleton, 120.0, "amc"); }, "amc trial " + std::to_string(trial));
    }
  }
}

}  // namespace
}  // namespace mv::io
