// BVH reader and writer: hand-computed forward kinematics on a tiny file, round trips, one precise message per kind
// of malformed input, robustness against truncation and corruption, and every shared motion-capture clip.
#include "keysketch/io/bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace keysketch::io {
namespace {

const char* const kMocapDir = KEYSKETCH_SHARED_DATA_DIR "/mocap";

// Two children of one root with the same joint angles but different rotation orders. Line numbers matter to the
// malformed-input tests below; they are noted on the right.
const std::string kTiny =
    "HIERARCHY\n"                                                                 // 1
    "ROOT hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "\tOFFSET 0 0 0\n"                                                            // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT zxy\n"                                                               // 6
    "\t{\n"                                                                       // 7
    "\t\tOFFSET 1 0 0\n"                                                          // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "\t\tEnd Site\n"                                                              // 10
    "\t\t{\n"                                                                     // 11
    "\t\t\tOFFSET 0 1 0\n"                                                        // 12
    "\t\t}\n"                                                                     // 13
    "\t}\n"                                                                       // 14
    "\tJOINT xyz\n"                                                               // 15
    "\t{\n"                                                                       // 16
    "\t\tOFFSET -1 0 0\n"                                                         // 17
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"                              // 18
    "\t\tEnd Site\n"                                                              // 19
    "\t\t{\n"                                                                     // 20
    "\t\t\tOFFSET 0 1 0\n"                                                        // 21
    "\t\t}\n"                                                                     // 22
    "\t}\n"                                                                       // 23
    "}\n"                                                                         // 24
    "MOTION\n"                                                                    // 25
    "Frames: 4\n"                                                                 // 26
    "Frame Time: 0.5\n"                                                           // 27
    "10 20 30 0 0 0 0 0 0 0 0 0\n"                                                // 28: root moved only
    "0 0 0 0 0 0 90 90 0 90 0 90\n"                                               // 29: X=90, Z=90 on both
    "0 0 0 0 0 30 0 0 0 0 0 0\n"                                                  // 30: root Y=30
    "0 0 0 90 0 0 0 90 0 0 0 0\n";                                                // 31: root Z=90, zxy X=90

enum TinyJoint { kHips, kZxy, kZxyEnd, kXyz, kXyzEnd };

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The same text with CRLF line endings.
std::string WithCrlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, const std::string& what) {
  EXPECT_LT((actual - expected).norm(), 1e-12)
      << what << ": got " << actual.transpose() << ", expected " << expected.transpose();
}

void ExpectSameClip(const BvhClip& a, const BvhClip& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].first_channel, b.joints[j].first_channel);
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site);
  }
  EXPECT_EQ(a.frame_time_s, b.frame_time_s);
  ASSERT_EQ(a.motion.rows(), b.motion.rows());
  ASSERT_EQ(a.motion.cols(), b.motion.cols());
  EXPECT_EQ(a.motion, b.motion);  // Exact: the writer prints the shortest round-tripping decimal.
}

TEST(ParseBvh, ReadsTheHierarchy) {
  Result<BvhClip> clip = ParseBvh(kTiny, "tiny.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  ASSERT_EQ(clip->joints.size(), 5u);
  EXPECT_EQ(clip->joints[kHips].name, "hips");
  EXPECT_EQ(clip->joints[kZxyEnd].name, "zxy_end");
  EXPECT_TRUE(clip->joints[kZxyEnd].end_site);
  EXPECT_EQ(clip->joints[kXyz].parent, kHips);
  EXPECT_EQ(clip->joints[kXyzEnd].parent, kXyz);
  EXPECT_EQ(clip->joints[kXyz].offset, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(clip->joints[kXyz].first_channel, 9);
  EXPECT_EQ(clip->joints[kZxy].channels,
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}));
  EXPECT_EQ(clip->frame_count(), 4);
  EXPECT_EQ(clip->motion.cols(), 12);
  EXPECT_DOUBLE_EQ(clip->frame_time_s, 0.5);
  EXPECT_EQ(clip->motion(1, 6), 90);
}

// Expected positions worked out by hand with Rx(90)·(x,y,z) = (x,−z,y), Ry(90)·(x,y,z) = (z,y,−x),
// Rz(90)·(x,y,z) = (−y,x,z).
TEST(BvhWorldPositions, MatchesHandComputedPositions) {
  Result<BvhClip> clip = ParseBvh(kTiny, "tiny.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();

  // Frame 0: only the root moves, to (10, 20, 30).
  std::vector<Eigen::Vector3d> p = BvhWorldPositions(*clip, 0);
  ExpectNear(p[kHips], {10, 20, 30}, "hips");
  ExpectNear(p[kZxy], {11, 20, 30}, "zxy");
  ExpectNear(p[kZxyEnd], {11, 21, 30}, "zxy_end");
  ExpectNear(p[kXyz], {9, 20, 30}, "xyz");
  ExpectNear(p[kXyzEnd], {9, 21, 30}, "xyz_end");

  // Frame 1: X = 90° and Z = 90° on both children; only the order differs.
  // ZXY: Rz·Rx·(0,1,0) = Rz·(0,0,1) = (0,0,1).   XYZ: Rx·Rz·(0,1,0) = Rx·(−1,0,0) = (−1,0,0).
  p = BvhWorldPositions(*clip, 1);
  ExpectNear(p[kZxy], {1, 0, 0}, "zxy");
  ExpectNear(p[kZxyEnd], {1, 0, 1}, "zxy_end (Rz·Rx)");
  ExpectNear(p[kXyz], {-1, 0, 0}, "xyz");
  ExpectNear(p[kXyzEnd], {-2, 0, 0}, "xyz_end (Rx·Rz)");

  // Frame 2: the root turns 30° about Y: (1,0,0) → (cos 30°, 0, −sin 30°).
  const double c = std::sqrt(3.0) / 2;
  p = BvhWorldPositions(*clip, 2);
  ExpectNear(p[kZxy], {c, 0, -0.5}, "zxy");
  ExpectNear(p[kZxyEnd], {c, 1, -0.5}, "zxy_end");
  ExpectNear(p[kXyz], {-c, 0, 0.5}, "xyz");
  ExpectNear(p[kXyzEnd], {-c, 1, 0.5}, "xyz_end");

  // Frame 3: parent and child rotations compose: root Z = 90°, zxy X = 90°.
  p = BvhWorldPositions(*clip, 3);
  ExpectNear(p[kZxy], {0, 1, 0}, "zxy");
  ExpectNear(p[kZxyEnd], {0, 1, 1}, "zxy_end = zxy + Rz·Rx·(0,1,0)");
  ExpectNear(p[kXyz], {0, -1, 0}, "xyz");
  ExpectNear(p[kXyzEnd], {-1, -1, 0}, "xyz_end = xyz + Rz·(0,1,0)");
}

TEST(BvhWorldPositions, PositionChannelsReplaceTheOffset) {
  const std::string text =
      "HIERARCHY\n"
      "ROOT root\n{\n OFFSET 5 5 5\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT child\n {\n  OFFSET 0 2 0\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
      "  End Site\n  {\n   OFFSET 0 0 1\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n"
      "1 2 3 0 7 0 0 0 0\n";
  Result<BvhClip> clip = ParseBvh(text, "positions.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  // The root always uses its position channels, in place of its OFFSET (5, 5, 5).
  const std::vector<Eigen::Vector3d> replaced = BvhWorldPositions(*clip, 0, NonRootTranslation::kReplaceOffset);
  ExpectNear(replaced[0], {1, 2, 3}, "root");
  ExpectNear(replaced[1], {1, 9, 3}, "child, position channels");
  ExpectNear(replaced[2], {1, 9, 4}, "child end");
  const std::vector<Eigen::Vector3d> ignored = BvhWorldPositions(*clip, 0, NonRootTranslation::kIgnore);
  ExpectNear(ignored[0], {1, 2, 3}, "root (its channels are never ignored)");
  ExpectNear(ignored[1], {1, 4, 3}, "child, OFFSET");
}

TEST(ParseBvh, AcceptsCrlfGluedLabelsTabsAndOddNumbers) {
  Result<BvhClip> crlf = ParseBvh(WithCrlf(kTiny), "crlf.bvh");
  ASSERT_TRUE(crlf.ok()) << crlf.error();
  Result<BvhClip> lf = ParseBvh(kTiny, "lf.bvh");
  ASSERT_TRUE(lf.ok());
  ExpectSameClip(*crlf, *lf);

  std::string odd = Replace(kTiny, "Frames: 4\n", "Frames:4\r\n");
  odd = Replace(odd, "Frame Time: 0.5", "Frame Time:\t.5");
  odd = Replace(odd, "10 20 30", "+10 2e1 30.");
  odd = Replace(odd, "OFFSET -1 0 0", "OFFSET -1 0 1.87007e-05");
  Result<BvhClip> clip = ParseBvh(odd, "odd.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_DOUBLE_EQ(clip->frame_time_s, 0.5);
  EXPECT_EQ(clip->motion(0, 0), 10);
  EXPECT_EQ(clip->motion(0, 1), 20);
  EXPECT_DOUBLE_EQ(clip->joints[kXyz].offset.z(), 1.87007e-05);
}

TEST(ParseBvh, AcceptsZeroFramesAndSpacesInNames) {
  std::string text = Replace(kTiny, "JOINT zxy", "JOINT left upper arm");
  text = text.substr(0, text.find("Frames:")) + "Frames: 0\nFrame Time: 0.1\n";
  Result<BvhClip> clip = ParseBvh(text, "empty_motion.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip->frame_count(), 0);
  EXPECT_EQ(clip->joints[kZxy].name, "left upper arm");
  EXPECT_EQ(clip->joints[kZxyEnd].name, "left upper arm_end");
}

TEST(WriteBvh, RoundTripGivesTheSameClipAndPositions) {
  Result<BvhClip> clip = ParseBvh(kTiny, "tiny.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  clip->motion(2, 5) = 1.0 / 3.0;  // A value with no short decimal form.
  const std::string text = WriteBvh(*clip);
  Result<BvhClip> again = ParseBvh(text, "written.bvh");
  ASSERT_TRUE(again.ok()) << again.error() << "\n" << text;
  ExpectSameClip(*clip, *again);
  for (int frame = 0; frame < clip->frame_count(); ++frame) {
    const auto before = BvhWorldPositions(*clip, frame);
    const auto after = BvhWorldPositions(*again, frame);
    for (size_t j = 0; j < before.size(); ++j) EXPECT_EQ(before[j], after[j]) << "frame " << frame << " joint " << j;
  }
}

TEST(WriteBvh, WritesChannelsOfAClipWhoseColumnsAreNotInFileOrder) {
  // Built by hand: the child's channels sit in columns 0–2, the root's in 3–5.
  BvhClip clip;
  clip.frame_time_s = 0.25;
  clip.joints.push_back(
      {"root", -1, {0, 0, 0}, {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition}, 3, false});
  clip.joints.push_back(
      {"child", 0, {0, 1, 0}, {BvhChannel::kXrotation, BvhChannel::kYrotation, BvhChannel::kZrotation}, 0, false});
  clip.joints.push_back({"child_end", 1, {0, 1, 0}, {}, 0, true});
  clip.motion.resize(1, 6);
  clip.motion << 90, 0, 0, 4, 5, 6;
  Result<BvhClip> again = ParseBvh(WriteBvh(clip), "written.bvh");
  ASSERT_TRUE(again.ok()) << again.error();
  const auto before = BvhWorldPositions(clip, 0);
  const auto after = BvhWorldPositions(*again, 0);
  ASSERT_EQ(after.size(), 3u);
  for (size_t j = 0; j < before.size(); ++j) ExpectNear(after[j], before[j], clip.joints[j].name);
  ExpectNear(after[2], {4, 6, 7}, "child_end = (4,5,6) + (0,1,0) + Rx(90)·(0,1,0)");
}

// ---- Malformed input: each kind of mistake has its own message and the line where it is.

struct Malformed {
  std::string what;
  std::string text;
  std::string message;
};

std::vector<Malformed> MalformedCases() {
  auto without_line = [](int line) {  // kTiny without line `line` (1-based).
    std::string text = kTiny;
    size_t start = 0;
    for (int l = 1; l < line; ++l) start = text.find('\n', start) + 1;
    text.erase(start, text.find('\n', start) + 1 - start);
    return text;
  };
  auto first_lines = [](int lines) {  // The first `lines` lines of kTiny.
    size_t end = 0;
    for (int l = 0; l < lines; ++l) end = kTiny.find('\n', end) + 1;
    return kTiny.substr(0, end);
  };
  std::string many_joints = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int k = 1; k <= 1000; ++k) many_joints += "JOINT j" + std::to_string(k) + " { OFFSET 0 0 0 CHANNELS 0 }\n";
  many_joints += "}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 0\n";
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int k = 1; k <= 100000; ++k) deep += "JOINT j {\nOFFSET 0 0 0\nCHANNELS 0\n";

  return {
      {"empty file", "", "bad.bvh:1: empty file"},
      {"only whitespace", " \n\t\r\n\n", "bad.bvh:1: empty file"},
      {"no HIERARCHY", Replace(kTiny, "HIERARCHY", "HIERARCH"),
       "bad.bvh:1: expected HIERARCHY at the start, found 'HIERARCH'"},
      {"no ROOT", Replace(kTiny, "ROOT hips", "JOINT hips"), "bad.bvh:2: expected ROOT after HIERARCHY, found 'JOINT'"},
      {"missing '{'", without_line(7), "bad.bvh:7: expected '{' after JOINT zxy, found 'OFFSET'"},
      {"missing '}'", without_line(23),
       "bad.bvh:24: expected JOINT, End Site or '}' in ROOT hips, found 'MOTION' (missing '}'?)"},
      {"JOINT without name", Replace(kTiny, "JOINT zxy", "JOINT"), "bad.bvh:6: expected a name after JOINT"},
      {"absurdly long name", Replace(kTiny, "JOINT zxy", "JOINT " + std::string(300, 'x')),
       "bad.bvh:6: joint name longer than 256 characters"},
      {"no OFFSET", Replace(kTiny, "OFFSET 1 0 0", ""), "bad.bvh:9: expected OFFSET in JOINT zxy, found 'CHANNELS'"},
      {"short OFFSET", Replace(kTiny, "OFFSET -1 0 0", "OFFSET -1 0"),
       "bad.bvh:17: OFFSET of JOINT xyz needs 3 numbers, found 'CHANNELS'"},
      {"infinite OFFSET", Replace(kTiny, "OFFSET -1 0 0", "OFFSET -1 inf 0"),
       "bad.bvh:17: OFFSET of JOINT xyz: 'inf' is not a finite number"},
      {"no CHANNELS", Replace(kTiny, "CHANNELS 3 Xrotation Yrotation Zrotation", ""),
       "bad.bvh:19: expected CHANNELS in JOINT xyz, found 'End'"},
      {"unknown channel", Replace(kTiny, "3 Zrotation Xrotation Yrotation", "3 Zrotation Wrotation Yrotation"),
       "bad.bvh:9: unknown channel 'Wrotation' in JOINT zxy"},
      {"fewer channels than counted", Replace(kTiny, "3 Xrotation Yrotation Zrotation", "3 Xrotation Yrotation"),
       "bad.bvh:18: CHANNELS of JOINT xyz says 3 but lists 2"},
      {"more channels than counted",
       Replace(kTiny, "3 Xrotation Yrotation Zrotation", "2 Xrotation Yrotation Zrotation"),
       "bad.bvh:18: CHANNELS of JOINT xyz says 2 but lists more"},
      {"channel count out of range", Replace(kTiny, "3 Xrotation Yrotation Zrotation", "7 Xrotation"),
       "bad.bvh:18: CHANNELS of JOINT xyz must start with a count from 0 to 6, found '7'"},
      {"duplicate channel", Replace(kTiny, "3 Xrotation Yrotation Zrotation", "3 Xrotation Xrotation Zrotation"),
       "bad.bvh:18: channel 'Xrotation' appears twice in JOINT xyz"},
      {"End without Site", Replace(kTiny, "End Site\n\t\t{\n\t\t\tOFFSET 0 1 0", "End Sight\n{\nOFFSET 0 1 0"),
       "bad.bvh:10: expected 'Site' after 'End', found 'Sight'"},
      {"channels in an End Site",
       Replace(kTiny, "OFFSET 0 1 0\n\t\t}\n\t}\n\tJOINT", "OFFSET 0 1 0\nCHANNELS 0\n\t\t}\n\t}\n\tJOINT"),
       "bad.bvh:13: expected '}' to close End Site of zxy, found 'CHANNELS'"},
      {"second ROOT", Replace(kTiny, "}\nMOTION", "}\nROOT other\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION"),
       "bad.bvh:25: second ROOT: only one skeleton per file is supported"},
      {"no MOTION", Replace(kTiny, "MOTION", "MOTOIN"),
       "bad.bvh:25: expected MOTION after the hierarchy, found 'MOTOIN'"},
      {"truncated in the hierarchy", first_lines(12),
       "bad.bvh:12: expected '}' to close End Site of zxy, found end of file (truncated file?)"},
      {"truncated inside a joint", first_lines(22),
       "bad.bvh:22: unexpected end of file in JOINT xyz (missing '}'? truncated file?)"},
      {"truncated before MOTION", first_lines(24),
       "bad.bvh:24: expected MOTION after the hierarchy, found end of file (truncated file?)"},
      {"truncated before Frame Time", first_lines(26),
       "bad.bvh:26: expected 'Frame Time:' after the Frames line, found end of file (truncated file?)"},
      {"truncated in a frame line", first_lines(29) + "0 0 0 0 0",
       "bad.bvh:30: frame 3 has 5 numbers, expected 12 (one per channel)"},
      {"no Frames", Replace(kTiny, "Frames: 4", "Frame: 4"),
       "bad.bvh:26: expected 'Frames:' after MOTION, found 'Frame:'"},
      {"fractional Frames", Replace(kTiny, "Frames: 4", "Frames: 2.5"),
       "bad.bvh:26: Frames: expected a whole number of frames, found '2.5'"},
      {"negative Frames", Replace(kTiny, "Frames: 4", "Frames: -1"),
       "bad.bvh:26: Frames: expected a whole number of frames, found '-1'"},
      {"negative Frame Time", Replace(kTiny, "Frame Time: 0.5", "Frame Time: -0.5"),
       "bad.bvh:27: Frame Time: expected a positive number of seconds, found '-0.5'"},
      {"NaN Frame Time", Replace(kTiny, "Frame Time: 0.5", "Frame Time: nan"),
       "bad.bvh:27: Frame Time: expected a positive number of seconds, found 'nan'"},
      {"numbers after Frame Time", Replace(kTiny, "Frame Time: 0.5", "Frame Time: 0.5 10"),
       "bad.bvh:27: unexpected '10' after Frame Time (frames start on the next line)"},
      {"too few numbers in a frame", Replace(kTiny, "0 0 0 0 0 30 0 0 0 0 0 0", "0 0 0 0 0 30 0 0 0 0 0"),
       "bad.bvh:30: frame 3 has 11 numbers, expected 12 (one per channel)"},
      {"too many numbers in a frame", Replace(kTiny, "90 0 90\n", "90 0 90 5\n"),
       "bad.bvh:29: frame 2 has 13 numbers, expected 12 (one per channel)"},
      {"fewer frames than Frames", Replace(kTiny, "Frames: 4", "Frames: 5"),
       "bad.bvh:31: truncated file: 'Frames: 5' but only 4 frame lines"},
      {"more frames than Frames", Replace(kTiny, "Frames: 4", "Frames: 3"),
       "bad.bvh:31: more frame lines than 'Frames: 3'"},
      {"NaN in a frame", Replace(kTiny, "90 0 90\n", "90 nan 90\n"),
       "bad.bvh:29: frame 2: 'nan' is not a finite number"},
      {"overflow in a frame", Replace(kTiny, "90 0 90\n", "90 1e999 90\n"),
       "bad.bvh:29: frame 2: '1e999' is not a finite number"},
      {"word in a frame", Replace(kTiny, "90 0 90\n", "90 0x1 90\n"), "bad.bvh:29: frame 2: '0x1' is not a number"},
      {"no channels at all", "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n",
       "bad.bvh:8: no joint has channels, so there is no motion to read"},
      {"too many joints", many_joints, "bad.bvh:1005: more than 1000 joints"},
      {"too deeply nested", deep, "bad.bvh:3003: more than 1000 joints"},
      {"too many motion values", Replace(kTiny, "Frames: 4", "Frames: 1000000"),
       "bad.bvh:26: Frames: 1000000 frames of 12 channels is more than the limit of 10000000 motion values"},
  };
}

TEST(ParseBvh, MalformedInputGivesItsOwnMessageAndLine) {
  for (const Malformed& c : MalformedCases()) {
    Result<BvhClip> clip = ParseBvh(c.text, "bad.bvh");
    ASSERT_FALSE(clip.ok()) << c.what;
    EXPECT_EQ(clip.error(), c.message) << c.what;
  }
}

TEST(ParseBvh, CrlfLineNumbersMatchLf) {
  Result<BvhClip> clip = ParseBvh(WithCrlf(Replace(kTiny, "90 0 90\n", "90 nan 90\n")), "bad.bvh");
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error(), "bad.bvh:29: frame 2: 'nan' is not a finite number");
}

TEST(ParseBvh, AThousandJointsIsStillFine) {
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int k = 1; k < 1000; ++k) text += "JOINT j" + std::to_string(k) + " { OFFSET 0 0 0 CHANNELS 0 }\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 0\n";
  Result<BvhClip> clip = ParseBvh(text, "big.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip->joints.size(), 1000u);
}

TEST(ReadBvh, MissingFileIsAnError) {
  const std::string path = KEYSKETCH_SOURCE_DIR "/no-such-file.bvh";
  Result<BvhClip> clip = ReadBvh(path);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error(), path + ": cannot open the file");  // as every reader says it (io::ReadFileBounded)
}

// Every prefix of a valid file and thousands of corrupted copies must come back as a value or a message, never a
// crash (run under ASan/UBSan to catch out-of-bounds reads).
TEST(ParseBvh, SurvivesTruncationAndCorruption) {
  const size_t motion_start = kTiny.find("MOTION");
  for (size_t n = 0; n < kTiny.size(); ++n) {
    Result<BvhClip> clip = ParseBvh(kTiny.substr(0, n), "cut.bvh");
    if (n <= motion_start) {
      EXPECT_FALSE(clip.ok()) << n;
      EXPECT_EQ(clip.error().rfind("cut.bvh:", 0), 0u) << clip.error();
    }
  }
  std::mt19937 random(12345);
  // Structure characters, digits, keyword letters, a NUL and a non-ASCII byte.
  const std::string alphabet =
      std::string("{}\n\r\t 0123456789.-+eE:JOINTEndSiteCHANNELSXYZrotationposition\x80") + '\0';
  for (int trial = 0; trial < 5000; ++trial) {
    std::string text = kTiny;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = random() % text.size();
      switch (random() % 3) {
        case 0: text[at] = alphabet[random() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + random() % 8); break;
        default: text.insert(at, 1, alphabet[random() % alphabet.size()]); break;
      }
      if (text.empty()) text = "x";
    }
    Result<BvhClip> clip = ParseBvh(text, "fuzz.bvh");
    if (clip.ok()) {
      for (int frame = 0; frame < clip->frame_count(); ++frame) (void)BvhWorldPositions(*clip, frame);
    } else {
      EXPECT_EQ(clip.error().rfind("fuzz.bvh:", 0), 0u) << clip.error();
    }
  }
}

// ---- The shared motion capture (README in the shared data folder).

struct ClipFacts {
  int joints;     // ROOT and JOINT entries.
  int end_sites;  // End Site entries (BvhClip::joints holds both).
  int frames;
  double fps;
};

// Per file, from the README and the files' headers: cmu135 19 joints and no End Sites; Hahne 31 + 7; meta 27 + 7;
// bandai 22 + 5. 120 fps (CMU), 119.88 fps (most meta takes), 30 fps (bandai, meta dab and zombie).
const std::map<std::string, ClipFacts>& ExpectedClips() {
  static const std::map<std::string, ClipFacts> kClips = {
      {"bandai/dataset-1_bye_normal_001.bvh", {22, 5, 111, 30}},
      {"bandai/dataset-1_byebye_normal_001.bvh", {22, 5, 121, 30}},
      {"bandai/dataset-1_call_normal_001.bvh", {22, 5, 171, 30}},
      {"bandai/dataset-1_dash_normal_001.bvh", {22, 5, 20, 30}},
      {"bandai/dataset-1_guide_normal_001.bvh", {22, 5, 86, 30}},
      {"bandai/dataset-1_punch_normal_001.bvh", {22, 5, 224, 30}},
      {"bandai/dataset-1_respond_normal_001.bvh", {22, 5, 106, 30}},
      {"bandai/dataset-1_run_normal_001.bvh", {22, 5, 24, 30}},
      {"bandai/dataset-1_walk-back_normal_001.bvh", {22, 5, 31, 30}},
      {"bandai/dataset-1_walk-left_normal_001.bvh", {22, 5, 135, 30}},
      {"bandai/dataset-1_walk_normal_001.bvh", {22, 5, 195, 30}},
      {"bandai/dataset-1_walk_old_001.bvh", {22, 5, 285, 30}},
      {"bandai/dataset-2_run_normal_001.bvh", {22, 5, 68, 30}},
      {"bandai/dataset-2_wave-both-hands_normal_001.bvh", {22, 5, 201, 30}},
      {"cmu/cmu131_01_start_walk_stop.bvh", {31, 7, 994, 120}},
      {"cmu/cmu135_frontkick.bvh", {19, 0, 1316, 120}},
      {"cmu/cmu135_mawashigeri_roundhouse_kick.bvh", {19, 0, 1472, 120}},
      {"cmu/cmu135_oiduki_lunge_punch.bvh", {19, 0, 2150, 120}},
      {"cmu/cmu14_14_jumping_jacks_first500.bvh", {31, 7, 500, 120}},
      {"meta/dab.bvh", {27, 7, 339, 30}},
      {"meta/jumping.bvh", {27, 7, 654, 119.88}},
      {"meta/run.bvh", {27, 7, 1080, 119.88}},
      {"meta/skipping_a.bvh", {27, 7, 1048, 119.88}},
      {"meta/twirling.bvh", {27, 7, 1249, 119.88}},
      {"meta/walk.bvh", {27, 7, 1922, 119.88}},
      {"meta/walk_side_punch.bvh", {27, 7, 943, 119.88}},
      {"meta/wave_hello.bvh", {27, 7, 839, 119.88}},
      {"meta/zombie.bvh", {27, 7, 779, 30}},
  };
  return kClips;
}

std::vector<std::string> SharedClips() {  // Relative to kMocapDir, sorted.
  std::vector<std::string> clips;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kMocapDir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") {
      clips.push_back(std::filesystem::relative(entry.path(), kMocapDir).generic_string());
    }
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

#define SKIP_WITHOUT_SHARED_MOCAP()                                                                           \
  if (!std::filesystem::is_directory(kMocapDir)) {                                                            \
    GTEST_SKIP() << "shared motion capture not found at " << kMocapDir << " (set KEYSKETCH_SHARED_DATA_DIR)"; \
  }

TEST(SharedMocap, EveryClipReadsWithTheDocumentedSkeletonAndFrameRate) {
  SKIP_WITHOUT_SHARED_MOCAP();
  const std::vector<std::string> clips = SharedClips();
  EXPECT_EQ(clips.size(), ExpectedClips().size());
  for (const std::string& name : clips) {
    SCOPED_TRACE(name);
    const auto expected = ExpectedClips().find(name);
    ASSERT_NE(expected, ExpectedClips().end()) << "a clip the README does not list";
    Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/" + name);
    ASSERT_TRUE(clip.ok()) << clip.error();
    const int end_sites = static_cast<int>(
        std::count_if(clip->joints.begin(), clip->joints.end(), [](const BvhJoint& j) { return j.end_site; }));
    EXPECT_EQ(static_cast<int>(clip->joints.size()) - end_sites, expected->second.joints);
    EXPECT_EQ(end_sites, expected->second.end_sites);
    EXPECT_EQ(clip->frame_count(), expected->second.frames);
    EXPECT_NEAR(1 / clip->frame_time_s, expected->second.fps, 0.01);
    EXPECT_TRUE(clip->motion.allFinite());
    // Bandai gives every joint 6 channels; the others only the root (and cmu135 also thorax and head).
    const bool bandai = name.starts_with("bandai/");
    const bool cmu135 = name.starts_with("cmu/cmu135_");
    for (const BvhJoint& joint : clip->joints) {
      if (joint.end_site) continue;
      const bool six = bandai || joint.parent < 0 || (cmu135 && (joint.name == "thorax" || joint.name == "head"));
      EXPECT_EQ(joint.channels.size(), six ? 6u : 3u) << joint.name;
    }
  }
}

TEST(SharedMocap, HahneClipsHonourMixedRotationOrders) {
  SKIP_WITHOUT_SHARED_MOCAP();
  Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/cmu/cmu131_01_start_walk_stop.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  const auto order = [&](const std::string& name) {
    for (const BvhJoint& joint : clip->joints) {
      if (joint.name == name) return joint.channels;
    }
    return std::vector<BvhChannel>{};
  };
  EXPECT_EQ(order("LeftKnee"),
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kYrotation, BvhChannel::kXrotation}));
  EXPECT_EQ(order("LeftElbow"),
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}));
}

TEST(SharedMocap, EveryClipRoundTripsThroughWriteBvh) {
  SKIP_WITHOUT_SHARED_MOCAP();
  for (const std::string& name : SharedClips()) {
    SCOPED_TRACE(name);
    Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/" + name);
    ASSERT_TRUE(clip.ok()) << clip.error();
    Result<BvhClip> again = ParseBvh(WriteBvh(*clip), name + " (written)");
    ASSERT_TRUE(again.ok()) << again.error();
    ExpectSameClip(*clip, *again);
    const int last = clip->frame_count() - 1;
    const auto before = BvhWorldPositions(*clip, last);
    const auto after = BvhWorldPositions(*again, last);
    for (size_t j = 0; j < before.size(); ++j) EXPECT_EQ(before[j], after[j]) << clip->joints[j].name;
  }
}

}  // namespace
}  // namespace keysketch::io
