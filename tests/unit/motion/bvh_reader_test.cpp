// BVH reader: every accepted variant gives the same motion as the plain file; every
// class of bad input is a ParseError naming the right line and what was expected; the
// three bundled CMU files read with the layout and values an independent parse finds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/motion/bvh.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {
namespace {

// Line numbers: 1 HIERARCHY, 2 ROOT, 6 JOINT knee, 9 knee CHANNELS, 10 End Site,
// 16 MOTION, 17 Frames, 18 Frame Time, 19-20 frames.
const std::string kBase =
    "HIERARCHY\n"
    "ROOT hip\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT knee\n"
    "  {\n"
    "    OFFSET 0 -10.5 0.25\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0083333\n"
    "1 2 3 4 5 6 7 8 9.5\n"
    "-1 -2 -3 -4 -5 -6 -7 -8 -0.1\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture does not contain '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string replaced_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// Parses `text`, expecting a ParseError at `line` whose message contains every fragment.
void expect_error(const std::string& text, long line, const std::vector<std::string>& fragments) {
  try {
    parse_bvh(text, "fixture.bvh");
    ADD_FAILURE() << "accepted bad input; expected an error at line " << line;
  } catch (const ParseError& error) {
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_EQ(error.file(), "fixture.bvh");
    const std::string what = error.what();
    EXPECT_EQ(what.rfind("fixture.bvh:" + std::to_string(line) + ": ", 0), 0u) << what;
    for (const std::string& fragment : fragments) EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

void expect_same_motion(const Motion& a, const Motion& b) {
  ASSERT_EQ(a.skeleton.joint_count(), b.skeleton.joint_count());
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const Joint& x = a.skeleton.joints[j];
    const Joint& y = b.skeleton.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.offset, y.offset);
    EXPECT_EQ(x.channels, y.channels);
    EXPECT_EQ(x.first_channel, y.first_channel);
    EXPECT_EQ(x.end_site.has_value(), y.end_site.has_value());
    if (x.end_site && y.end_site) {
      EXPECT_EQ(*x.end_site, *y.end_site);
    }
  }
  EXPECT_EQ(a.frame_time_s, b.frame_time_s);
  ASSERT_EQ(a.frames.rows(), b.frames.rows());
  ASSERT_EQ(a.frames.cols(), b.frames.cols());
  EXPECT_TRUE(a.frames == b.frames);
}

// ---------------------------------------------------------------- accepted input

TEST(BvhReader, ParsesThePlainFile) {
  const Motion motion = parse_bvh(kBase, "base.bvh");
  ASSERT_EQ(motion.skeleton.joint_count(), 2);
  const Joint& hip = motion.skeleton.joints[0];
  const Joint& knee = motion.skeleton.joints[1];
  EXPECT_EQ(hip.name, "hip");
  EXPECT_EQ(hip.parent, -1);
  EXPECT_EQ(hip.offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(hip.channels,
            (std::vector<ChannelType>{ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                                      ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation}));
  EXPECT_FALSE(hip.end_site.has_value());
  EXPECT_EQ(knee.name, "knee");
  EXPECT_EQ(knee.parent, 0);
  EXPECT_EQ(knee.offset, Eigen::Vector3d(0, -10.5, 0.25));
  EXPECT_EQ(knee.first_channel, 6);
  ASSERT_TRUE(knee.end_site.has_value());
  EXPECT_EQ(*knee.end_site, Eigen::Vector3d(0, -5, 0));
  EXPECT_TRUE(knee.axis.isIdentity(0.0));
  EXPECT_EQ(motion.frame_time_s, 0.0083333);
  ASSERT_EQ(motion.frame_count(), 2);
  ASSERT_EQ(motion.frames.cols(), 9);
  EXPECT_EQ(motion.frames(0, 0), 1.0f);
  EXPECT_EQ(motion.frames(0, 8), 9.5f);
  EXPECT_EQ(motion.frames(1, 3), -4.0f);
  EXPECT_EQ(motion.frames(1, 8), -0.1f);  // correctly rounded, as std::strtof gives
}

TEST(BvhReader, AcceptsCrlfLineEnds) {
  expect_same_motion(parse_bvh(replaced_all(kBase, "\n", "\r\n"), "crlf.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, AcceptsCrOnlyLineEnds) {
  expect_same_motion(parse_bvh(replaced_all(kBase, "\n", "\r"), "cr.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, AcceptsMixedLineEnds) {
  std::string mixed;
  int line = 0;
  for (char c : kBase) {
    if (c != '\n') {
      mixed += c;
      continue;
    }
    const char* ends[] = {"\n", "\r\n", "\r"};
    mixed += ends[line++ % 3];
  }
  expect_same_motion(parse_bvh(mixed, "mixed.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, LineNumbersCountEveryKindOfLineEnd) {
  // Line 20 has a bad value whichever way lines end.
  const std::string bad = replaced(kBase, "-7 -8 -0.1", "-7 -8 oops");
  for (const std::string end : {"\n", "\r\n", "\r"}) {
    expect_error(replaced_all(bad, "\n", end), 20, {"'oops'", "is not a number", "knee.Yrotation"});
  }
}

TEST(BvhReader, AcceptsUtf8ByteOrderMark) {
  expect_same_motion(parse_bvh("\xEF\xBB\xBF" + kBase, "bom.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, AcceptsTabsEverywhere) {
  std::string tabbed = replaced_all(kBase, "  ", "\t");
  tabbed = replaced_all(tabbed, " ", "\t");  // also between keywords and values
  tabbed = replaced(tabbed, "End\tSite", "End Site");
  tabbed = replaced(tabbed, "Frame\tTime", "Frame \t Time");
  expect_same_motion(parse_bvh(tabbed, "tabs.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, AcceptsBlankLinesAndTrailingBlanks) {
  std::string spaced = replaced_all(kBase, "\n", " \t\n\n");
  spaced = "\n\n" + spaced + "\n   \n";
  expect_same_motion(parse_bvh(spaced, "blank.bvh"), parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReader, AcceptsFrameTimeWithoutLeadingZero) {
  const Motion motion = parse_bvh(replaced(kBase, "0.0083333", ".0083333"), "mb.bvh");
  EXPECT_EQ(motion.frame_time_s, 0.0083333);
}

TEST(BvhReader, AcceptsHeaderSpellingsAndMissingFinalLineEnd) {
  // "Frames:\t2", "Frame Time:.01" without a blank, lower-case keywords, no final newline.
  std::string text = replaced(kBase, "Frames: 2", "frames:\t2");
  text = replaced(text, "Frame Time: 0.0083333", "Frame Time:.01");
  text = replaced(text, "End Site", "End site");
  text = replaced(text, "CHANNELS 3 Zrotation Xrotation Yrotation", "channels 3 ZROTATION xrotation Yrotation");
  text.pop_back();
  const Motion motion = parse_bvh(text, "spellings.bvh");
  EXPECT_EQ(motion.frame_time_s, 0.01);
  EXPECT_EQ(motion.frame_count(), 2);
  EXPECT_EQ(motion.skeleton.joints[1].channels,
            (std::vector<ChannelType>{ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation}));
  EXPECT_EQ(motion.frames(1, 8), -0.1f);
}

TEST(BvhReader, AcceptsNumberForms) {
  const Motion motion =
      parse_bvh(replaced(kBase, "1 2 3 4 5 6 7 8 9.5", "+1 2. .5 -.25 1e2 -2.5E-1 4.63496e-14 -0 1e-41"), "forms.bvh");
  EXPECT_EQ(motion.frames(0, 0), 1.0f);
  EXPECT_EQ(motion.frames(0, 1), 2.0f);
  EXPECT_EQ(motion.frames(0, 2), 0.5f);
  EXPECT_EQ(motion.frames(0, 3), -0.25f);
  EXPECT_EQ(motion.frames(0, 4), 100.0f);
  EXPECT_EQ(motion.frames(0, 5), -0.25f);
  EXPECT_EQ(motion.frames(0, 6), 4.63496e-14f);
  EXPECT_EQ(motion.frames(0, 7), 0.0f);
  EXPECT_TRUE(std::signbit(motion.frames(0, 7)));
  EXPECT_EQ(motion.frames(0, 8), std::strtof("1e-41", nullptr));  // a subnormal float, not an error
}

TEST(BvhReader, AcceptsPositionChannelsOnANonRootJoint) {
  const std::string text = replaced(replaced(kBase, "CHANNELS 3 Zrotation Xrotation Yrotation",
                                             "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
                                    "-1 -2 -3 -4 -5 -6 -7 -8 -0.1", "-1 -2 -3 -4 -5 -6 -7 -8 -0.1 10 11 12");
  const Motion motion = parse_bvh(replaced(text, "7 8 9.5", "7 8 9.5 13 14 15"), "positions.bvh");
  const Joint& knee = motion.skeleton.joints[1];
  ASSERT_EQ(knee.channels.size(), 6u);
  EXPECT_EQ(knee.channels[0], ChannelType::Xposition);
  EXPECT_EQ(motion.skeleton.channel_count(), 12);
  EXPECT_EQ(motion.frames(0, 11), 15.0f);
  EXPECT_EQ(motion.frames(1, 9), 10.0f);
}

TEST(BvhReader, AcceptsEveryRotationOrder) {
  const std::vector<std::vector<std::string>> orders = {{"X", "Y", "Z"}, {"X", "Z", "Y"}, {"Y", "X", "Z"},
                                                        {"Y", "Z", "X"}, {"Z", "X", "Y"}, {"Z", "Y", "X"}};
  for (const auto& order : orders) {
    const std::string channels = order[0] + "rotation " + order[1] + "rotation " + order[2] + "rotation";
    const std::string text = replaced(kBase, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 " + channels);
    const Motion motion = parse_bvh(replaced(text, "Zrotation Xrotation Yrotation", channels), "order.bvh");
    for (const Joint& joint : motion.skeleton.joints) {
      const std::size_t first = joint.channels.size() - 3;
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(std::string(to_string(joint.channels[first + a])), order[a] + "rotation") << channels;
      }
    }
  }
}

TEST(BvhReader, AcceptsOtherChannelLayouts) {
  // A root with rotations only, a joint without channels, a joint with one rotation.
  const std::string text =
      "HIERARCHY\nROOT pelvis\n{\nOFFSET 1 2 3\nCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "JOINT fixed\n{\nOFFSET 0 1 0\nCHANNELS 0\n"
      "JOINT hinge\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.04\n10 20 30 40\n";
  const Motion motion = parse_bvh(text, "layouts.bvh");
  ASSERT_EQ(motion.skeleton.joint_count(), 3);
  EXPECT_EQ(motion.skeleton.joints[1].channels.size(), 0u);
  EXPECT_EQ(motion.skeleton.joints[2].first_channel, 3);
  EXPECT_EQ(motion.skeleton.joints[2].parent, 1);
  EXPECT_EQ(motion.frames(0, 3), 40.0f);
}

TEST(BvhReader, AcceptsNamesWithSpacesAndBracesOnTheNameLine) {
  std::string text = replaced(kBase, "JOINT knee\n  {\n", "JOINT left knee {\n");
  text = replaced(text, "End Site\n    {\n", "End Site {\n");
  const Motion motion = parse_bvh(text, "names.bvh");
  EXPECT_EQ(motion.skeleton.joints[1].name, "left knee");
  ASSERT_TRUE(motion.skeleton.joints[1].end_site.has_value());
  EXPECT_EQ(*motion.skeleton.joints[1].end_site, Eigen::Vector3d(0, -5, 0));
}

TEST(BvhReader, DeepHierarchiesNeedNoRecursion) {
  const int depth = 20000;
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j < depth; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  for (int j = 0; j < depth; ++j) text += "} ";  // all closing braces on one line
  text += "\nMOTION\nFrames: 1\nFrame Time: 1\n5\n";
  const Motion motion = parse_bvh(text, "deep.bvh");
  EXPECT_EQ(motion.skeleton.joint_count(), depth);
  EXPECT_EQ(motion.skeleton.joints[depth - 1].parent, depth - 2);
}

// ---------------------------------------------------------------- rejected input

TEST(BvhReaderErrors, MissingHierarchy) {
  expect_error(replaced(kBase, "HIERARCHY\n", ""), 1, {"found 'ROOT'", "expected HIERARCHY"});
  expect_error("", 1, {"an empty file", "expected HIERARCHY"});
  expect_error("\xEF\xBB\xBF\n\n", 3, {"expected HIERARCHY"});
  expect_error("HIERARCHY\n\nJOINT x\n", 3, {"found 'JOINT'", "expected 'ROOT name'"});
}

TEST(BvhReaderErrors, MissingMotion) {
  expect_error(replaced(kBase, "MOTION\n", ""), 16, {"found 'Frames:'", "expected MOTION"});
  expect_error(kBase.substr(0, kBase.find("MOTION")), 16, {"file ends after the hierarchy", "expected MOTION"});
  expect_error(replaced(kBase, "MOTION\n", "MOTION data\n"), 16, {"'data'", "expected the end of the line"});
}

TEST(BvhReaderErrors, UnbalancedBraces) {
  // A missing '}': MOTION arrives while the root is still open.
  expect_error(replaced(kBase, "    }\n  }\n", "    }\n"), 15,
               {"MOTION inside joint 'hip' opened at line 2", "expected '}'"});
  // One '}' too many.
  expect_error(replaced(kBase, "}\nMOTION", "}\n}\nMOTION"), 16, {"'}' without a matching '{'", "expected MOTION"});
  // A missing '{'.
  expect_error(replaced(kBase, "  JOINT knee\n  {\n", "  JOINT knee\n"), 7,
               {"after the name of joint 'knee'", "expected '{'"});
  // The file ends inside the hierarchy.
  expect_error(kBase.substr(0, kBase.find("    End Site")), 10,
               {"file ends inside joint 'knee' opened at line 6", "expected '}'"});
}

TEST(BvhReaderErrors, DuplicateJointNames) {
  expect_error(replaced(kBase, "JOINT knee", "JOINT hip"), 6,
               {"duplicate joint name 'hip' (first defined at line 2)", "expected unique joint names"});
}

TEST(BvhReaderErrors, MoreFramesDeclaredThanPresent) {
  expect_error(replaced(kBase, "Frames: 2", "Frames: 3"), 21,
               {"file ends after 2 frame lines", "expected 3 as declared by 'Frames:' at line 17"});
}

TEST(BvhReaderErrors, FewerFramesDeclaredThanPresent) {
  expect_error(replaced(kBase, "Frames: 2", "Frames: 1"), 20,
               {"more frame lines than 'Frames: 1' (line 17)", "expected exactly 1"});
}

TEST(BvhReaderErrors, HugeFrameCountDoesNotAllocateFromTheHeader) {
  // Allocating 99999999999 x 9 floats would be 3.6 TB; the reader must fail on the
  // missing lines instead (a bad_alloc or an out-of-memory kill would fail this test).
  expect_error(replaced(kBase, "Frames: 2", "Frames: 99999999999"), 21,
               {"file ends after 2 frame lines", "expected 99999999999"});
  expect_error(replaced(kBase, "Frames: 2", "Frames: 99999999999999999999999"), 17,
               {"is not an integer", "expected 'Frames: count'"});
}

TEST(BvhReaderErrors, TooFewValuesOnALine) {
  expect_error(replaced(kBase, "1 2 3 4 5 6 7 8 9.5", "1 2 3 4 5 6 7 8"), 19,
               {"frame 0 has 8 values", "expected 9 (one per channel)"});
}

TEST(BvhReaderErrors, TooManyValuesOnALine) {
  expect_error(replaced(kBase, "-8 -0.1", "-8 -0.1 3 4"), 20,
               {"frame 1 has 11 values", "expected 9 (one per channel)"});
}

TEST(BvhReaderErrors, NonNumericValues) {
  expect_error(replaced(kBase, "1 2 3", "1 x 3"), 19,
               {"value 2 of frame 0 (hip.Yposition) 'x' is not a number", "expected a finite decimal number"});
  expect_error(replaced(kBase, "1 2 3", "1 2.5x 3"), 19, {"'2.5x' is not a number"});
  expect_error(replaced(kBase, "1 2 3", "1 2,5 3"), 19, {"'2,5' is not a number"});
  expect_error(replaced(kBase, "1 2 3", "1 0x10 3"), 19, {"'0x10' is not a number"});
  expect_error(replaced(kBase, "1 2 3", "1 - 3"), 19, {"'-' is not a number"});
  expect_error(replaced(kBase, "1 2 3", std::string("1 \0 3", 5)), 19, {"is not a number"});
  expect_error(replaced(kBase, "OFFSET 0 -10.5 0.25", "OFFSET 0 ten 0.25"), 8,
               {"OFFSET value 'ten' is not a number", "expected a finite number"});
}

TEST(BvhReaderErrors, NanAndInfinity) {
  for (const std::string bad : {"nan", "NaN", "inf", "-inf", "infinity", "nan(0x1)"}) {
    expect_error(replaced(kBase, "-4 -5", "-4 " + bad), 20,
                 {"'" + bad + "' is not finite", "expected a finite decimal number"});
  }
  expect_error(replaced(kBase, "-4 -5", "-4 1e39"), 20, {"'1e39' is out of range"});  // beyond float
  expect_error(replaced(kBase, "OFFSET 0 0 0", "OFFSET 0 nan 0"), 4, {"OFFSET value 'nan' is not finite"});
  expect_error(replaced(kBase, "0.0083333", "inf"), 18,
               {"frame time 'inf' is not finite", "expected 'Frame Time: seconds'"});
}

TEST(BvhReaderErrors, FrameTimeMissingZeroOrNegative) {
  expect_error(replaced(kBase, "Frame Time: 0.0083333\n", ""), 18, {"found '1'", "expected 'Frame Time: seconds'"});
  expect_error(replaced(kBase, "0.0083333", "0"), 18, {"Frame Time: 0", "expected a positive number of seconds"});
  expect_error(replaced(kBase, "0.0083333", "-0.01"), 18,
               {"Frame Time: -0.01", "expected a positive number of seconds"});
  expect_error(replaced(kBase, "0.0083333", ""), 18, {"frame time missing, expected 'Frame Time: seconds'"});
  expect_error(replaced(kBase, "0.0083333", "fast"), 18, {"'fast' is not a number"});
  expect_error(replaced(kBase, "Frame Time: 0.0083333\n1 2 3 4 5 6 7 8 9.5\n-1 -2 -3 -4 -5 -6 -7 -8 -0.1\n", ""), 18,
               {"file ends after MOTION", "expected 'Frame Time: seconds'"});
}

TEST(BvhReaderErrors, FramesLineMissingOrBad) {
  // "Frame Time" may come first; then the first frame line is where "Frames" is missing.
  expect_error(replaced(kBase, "Frames: 2\n", ""), 18, {"found '1'", "expected 'Frames: count'"});
  expect_error(replaced(kBase, "Frames: 2", "Frames:"), 17, {"frame count missing", "expected 'Frames: count'"});
  expect_error(replaced(kBase, "Frames: 2", "Frames: two"), 17, {"frame count 'two' is not an integer"});
  expect_error(replaced(kBase, "Frames: 2", "Frames: -2"), 17, {"Frames: -2", "expected at least one frame"});
}

TEST(BvhReaderErrors, ZeroFrames) {
  expect_error(replaced(kBase, "Frames: 2", "Frames: 0"), 17, {"Frames: 0", "expected at least one frame"});
}

TEST(BvhReaderErrors, TruncatedFile) {
  // Cut in the middle of the last frame line.
  expect_error(kBase.substr(0, kBase.find("-5 -6")), 20, {"frame 1 has 4 values", "expected 9", "truncated"});
  // Every prefix that ends before the last value starts is rejected with a ParseError;
  // none crashes, hangs or throws anything else.
  const std::size_t last_value = kBase.rfind(' ') + 1;
  for (std::size_t length = 0; length < last_value; ++length) {
    EXPECT_THROW(parse_bvh(kBase.substr(0, length), "prefix.bvh"), ParseError) << "prefix of " << length << " bytes";
  }
}

TEST(BvhReaderErrors, TruncatedRealFile) {
  // The MotionBuilder file (mixed CRLF/LF) cut at 40 places: always a ParseError, and in
  // the motion section it names the last, partial line or the end of the file.
  const std::string text = read_file_bytes(std::string(MV_SAMPLE_DATA_DIR) + "/cmu-13_26.bvh");
  const std::size_t motion_at = text.find("MOTION");
  std::mt19937 random(99);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t length = random() % (text.size() - 1);
    const std::string prefix = text.substr(0, length);
    try {
      parse_bvh(prefix, "cut.bvh");
      ADD_FAILURE() << "accepted a file cut at byte " << length;
    } catch (const ParseError& error) {
      if (length > motion_at + 100) {
        long lines = 1;
        for (std::size_t i = 0; i < prefix.size(); ++i) {
          if (prefix[i] == '\n' || (prefix[i] == '\r' && (i + 1 == prefix.size() || prefix[i + 1] != '\n'))) ++lines;
        }
        EXPECT_EQ(error.line(), lines) << error.what();
      }
    }
  }
}

TEST(BvhReaderErrors, UnknownChannelName) {
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation Xrotation", "CHANNELS 3 Zrotation Wrotation"), 9,
               {"unknown channel name 'Wrotation'", "expected one of Xposition, Yposition, Zposition, Xrotation"});
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation Zrotation"),
               9, {"channel 'Zrotation' listed twice"});
}

TEST(BvhReaderErrors, ChannelsCountMismatch) {
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation"), 9,
               {"CHANNELS declares 3 channels but lists 2", "expected 3 channel names on the same line"});
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation", "CHANNELS 2 Zrotation"), 9, {"declares 2 channels but lists 3"});
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation", "CHANNELS three Zrotation"), 9,
               {"CHANNELS count 'three' is not a non-negative integer"});
  expect_error(replaced(kBase, "CHANNELS 3 Zrotation", "CHANNELS -3 Zrotation"), 9, {"is not a non-negative integer"});
}

TEST(BvhReaderErrors, OtherStructuralMistakes) {
  expect_error(replaced(kBase, "OFFSET 0 -10.5 0.25", "OFFSET 0 -10.5"), 8, {"OFFSET has 2 numbers", "expected 3"});
  expect_error(replaced(kBase, "OFFSET 0 -10.5 0.25", "OFFSET 0 -10.5 0.25 1"), 8, {"OFFSET has more than 3 numbers"});
  expect_error(replaced(kBase, "    OFFSET 0 -10.5 0.25\n", ""), 13,
               {"joint 'knee' (opened at line 6) has no OFFSET", "expected 'OFFSET x y z'"});
  expect_error(replaced(kBase, "      OFFSET 0 -5 0\n", ""), 12, {"End Site of joint 'knee'", "has no OFFSET"});
  expect_error(replaced(kBase, "End Site", "End Point"), 10, {"'End Point'", "expected 'End Site'"});
  expect_error(replaced(kBase, "JOINT knee", "JOINT"), 6, {"JOINT without a name"});
  expect_error(replaced(kBase, "}\nMOTION", "}\nROOT other\nMOTION"), 16, {"a second ROOT", "expected MOTION"});
  expect_error(replaced(kBase, "      OFFSET 0 -5 0\n", "      OFFSET 0 -5 0\n      CHANNELS 1 Xrotation\n"), 13,
               {"CHANNELS in End Site of joint 'knee'"});
  expect_error(replaced(kBase, "  CHANNELS 6", "  FOO 6"), 5,
               {"unexpected 'FOO' in joint 'hip'", "expected OFFSET, CHANNELS, JOINT, End Site or '}'"});
  // CHANNELS after a child would put the columns out of joint order.
  expect_error(
      replaced(replaced(kBase, "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n", ""),
               "  }\n}\n", "  }\n  CHANNELS 1 Xrotation\n}\n"),
      14, {"after its first child JOINT", "expected CHANNELS before the children"});
  expect_error("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n", 7,
               {"declares no channels", "expected at least one CHANNELS entry"});
}

TEST(BvhReaderErrors, RandomCorruptionIsAlwaysAParseError) {
  // Deterministic mutations of the fixture: each parses or throws ParseError, never
  // another exception (bad_alloc, out_of_range) or a crash.
  std::mt19937 random(12345);
  const std::string alphabet = "{} \t\r\n0123456789.-+eE:abcHIERARCHYROOTJOINTOFFSETCHANNELSMOTIONFrames\xEF\xBB\xBF";
  int rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = kBase;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % text.size();
      switch (random() % 3) {
        case 0:
          text[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          text.erase(at, 1 + random() % 8);
          break;
        default:
          text.insert(at, 1, alphabet[random() % alphabet.size()]);
          break;
      }
      if (text.empty()) text.push_back('x');
    }
    try {
      const Motion motion = parse_bvh(text, "mutant.bvh");
      EXPECT_EQ(motion.frames.cols(), motion.skeleton.channel_count());
      EXPECT_TRUE(motion.frames.allFinite());
    } catch (const ParseError& error) {
      ++rejected;
      EXPECT_GE(error.line(), 1);
    }
  }
  EXPECT_GT(rejected, 1000);
}

TEST(BvhReaderErrors, UnreadableFile) {
  try {
    read_bvh(std::string(MV_TEST_DATA_DIR) + "/bvh/does-not-exist.bvh");
    ADD_FAILURE() << "read a missing file";
  } catch (const ParseError& error) {
    EXPECT_EQ(error.line(), 0);
  }
}

// ---------------------------------------------------------------- fixtures on disk

TEST(BvhReader, ReadsFixtureFile) {
  const Motion motion = read_bvh(std::string(MV_TEST_DATA_DIR) + "/bvh/two_joints_crlf_bom.bvh");
  expect_same_motion(motion, parse_bvh(kBase, "base.bvh"));
}

TEST(BvhReaderErrors, FixtureFileErrorNamesThePath) {
  const std::string path = std::string(MV_TEST_DATA_DIR) + "/bvh/bad_value_line_20.bvh";
  try {
    read_bvh(path);
    ADD_FAILURE() << "accepted " << path;
  } catch (const ParseError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.line(), 20);
    EXPECT_EQ(std::string(error.what()).rfind(path + ":20: ", 0), 0u) << error.what();
  }
}

// ---------------------------------------------------------------- the bundled CMU files

struct SampleFile {
  const char* name;
  const char* root;
  int joints;
  int channels;
  int frames;
  int end_sites;
};

class BvhSampleFile : public ::testing::TestWithParam<SampleFile> {};

/// Every number after the "Frame Time" line, parsed by std::strtof on stream tokens: an
/// implementation independent of the reader's.
std::vector<float> independent_values(const std::string& text) {
  std::string normalised = text;
  for (char& c : normalised) {
    if (c == '\r') c = '\n';
  }
  const std::size_t header = normalised.find("Frame Time:");
  std::istringstream in(normalised.substr(normalised.find('\n', header) + 1));
  std::vector<float> values;
  for (std::string token; in >> token;) values.push_back(std::strtof(token.c_str(), nullptr));
  return values;
}

TEST_P(BvhSampleFile, ReadsTheLayoutAndEveryValue) {
  const SampleFile& sample = GetParam();
  const std::string path = std::string(MV_SAMPLE_DATA_DIR) + "/" + sample.name;
  const Motion motion = read_bvh(path);
  EXPECT_EQ(motion.skeleton.joint_count(), sample.joints);
  EXPECT_EQ(motion.skeleton.channel_count(), sample.channels);
  EXPECT_EQ(motion.frame_count(), sample.frames);
  EXPECT_NEAR(motion.frame_time_s, 1.0 / 120.0, 1e-6);
  EXPECT_EQ(motion.skeleton.joints[0].name, sample.root);
  EXPECT_EQ(motion.skeleton.joints[0].channels.size(), 6u);
  int end_sites = 0;
  for (const Joint& joint : motion.skeleton.joints) {
    end_sites += joint.end_site ? 1 : 0;
    if (joint.parent >= 0) {
      EXPECT_EQ(joint.channels.size(), 3u) << joint.name;
    }
  }
  EXPECT_EQ(end_sites, sample.end_sites);

  const std::vector<float> expected = independent_values(read_file_bytes(path));
  ASSERT_EQ(expected.size(), static_cast<std::size_t>(motion.frames.size()));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(motion.frames.data()[i], expected[i]) << "value " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Cmu, BvhSampleFile,
                         ::testing::Values(SampleFile{"14_07.bvh", "hip", 43, 132, 2219, 14},
                                           SampleFile{"05_01.bvh", "hip", 43, 132, 599, 14},
                                           SampleFile{"cmu-13_26.bvh", "Hips", 31, 96, 3029, 7}),
                         [](const auto& info) {
                           std::string name = info.param.name;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(BvhReader, SampleFilesHaveTheConvertersChannelOrders) {
  const Motion daz = read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/14_07.bvh");
  const Joint& hip = daz.skeleton.joints[0];
  EXPECT_EQ(hip.channels[3], ChannelType::Zrotation);
  EXPECT_EQ(hip.channels[4], ChannelType::Yrotation);
  EXPECT_EQ(hip.channels[5], ChannelType::Xrotation);
  const Joint& abdomen = daz.skeleton.joints[1];
  EXPECT_EQ(abdomen.name, "abdomen");
  EXPECT_EQ(abdomen.offset, Eigen::Vector3d(0, 20.6881, -0.73152));
  EXPECT_EQ(abdomen.channels[0], ChannelType::Zrotation);
  EXPECT_EQ(abdomen.channels[1], ChannelType::Xrotation);
  EXPECT_EQ(daz.frames(0, 0), 5.12988f);
  EXPECT_EQ(daz.frames(0, 1), 83.9933f);
  EXPECT_EQ(daz.frames(0, 2), -24.3631f);

  const Motion mb = read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/cmu-13_26.bvh");
  EXPECT_EQ(mb.frame_time_s, 0.0083333);
  EXPECT_EQ(mb.skeleton.joints[1].name, "LHipJoint");
  EXPECT_EQ(mb.skeleton.joints[1].channels[0], ChannelType::Zrotation);
  EXPECT_EQ(mb.skeleton.joints[1].channels[1], ChannelType::Yrotation);
  EXPECT_EQ(mb.frames(0, 1), 18.6574f);
  EXPECT_EQ(mb.frames(mb.frame_count() - 1, 95), -2.3096f);
}

}  // namespace
}  // namespace mv::io
