// Every limit of keysketch/core/limits.h (docs/limits.md), checked at the reader that enforces it: input at the limit
// is read, input one over it is refused with one line naming the file, the place and the limit; a number that is
// not finite is refused where it stands in every kind of file.
#include "keysketch/core/limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "json_file.h"  // src/io: ParseJson, the one parse every JSON reader shares
#include "keysketch/animate/animation.h"
#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/choices_file.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/mocap_map.h"
#include "keysketch/io/poses_file.h"
#include "keysketch/io/poses_reader.h"
#include "keysketch/io/project_file.h"
#include "keysketch/io/read_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/scan/scan.h"
#include "temp_dir.h"

namespace keysketch::io {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// A file of `bytes` bytes (sparse: nothing is written), for the file size limits.
std::string SparseFile(const testing::TempDir& dir, const std::string& name, std::int64_t bytes) {
  const std::string path = dir.Write(name, "");
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(bytes));
  return path;
}

std::string TooBig(const std::string& path, std::int64_t limit) {
  return path + ": the file is " + std::to_string(limit + 1) + " bytes; at most " + std::to_string(limit) + " are read";
}

TEST(LimitsTest, FileSizeOfEveryReader) {
  testing::TempDir dir;
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  const std::string json_path = SparseFile(dir, "big.json", kMaxJsonFileBytes + 1);
  EXPECT_EQ(ReadTemplate(json_path).error(), TooBig(json_path, kMaxJsonFileBytes));
  EXPECT_EQ(ReadFigure(json_path).error(), TooBig(json_path, kMaxJsonFileBytes));
  EXPECT_EQ(ReadChoices(json_path, human, 8).error(), TooBig(json_path, kMaxJsonFileBytes));
  EXPECT_EQ(ReadPosesJoints(json_path, human).error(), TooBig(json_path, kMaxJsonFileBytes));
  EXPECT_EQ(ReadMocapMap(json_path).error(), TooBig(json_path, kMaxJsonFileBytes));
  const std::string bvh_path = SparseFile(dir, "big.bvh", kMaxBvhFileBytes + 1);
  EXPECT_EQ(ReadBvh(bvh_path).error(), TooBig(bvh_path, kMaxBvhFileBytes));
  const std::string image_path = SparseFile(dir, "big.png", kMaxImageFileBytes + 1);
  scan::ScanOptions options;
  options.joint_count = 15;
  EXPECT_EQ(scan::ScanImageFile(image_path, options).error(), TooBig(image_path, kMaxImageFileBytes));
  // At the limit the size is no reason to refuse: the file is read (and its zero bytes are not JSON).
  const std::string at_limit = SparseFile(dir, "at.json", kMaxJsonFileBytes);
  EXPECT_THAT(ReadFigure(at_limit).error(), HasSubstr("not valid JSON"));
}

// A device has no end and a FIFO blocks its reader until a writer comes: each reader refuses both before opening
// them (issue 13: `keysketch scan /dev/zero` grew past 6 GB; a FIFO blocked forever).
TEST(LimitsTest, DevicesAndPipesAreRefusedUnread) {
  testing::TempDir dir;
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  scan::ScanOptions options;
  options.joint_count = 15;
  EXPECT_EQ(ReadFigure("/dev/zero").error(), "/dev/zero: is a device, not a file");
  EXPECT_EQ(ReadBvh("/dev/zero").error(), "/dev/zero: is a device, not a file");
  EXPECT_EQ(scan::ScanImageFile("/dev/zero", options).error(), "/dev/zero: is a device, not a file");
  const std::string fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Run aside: should a reader block on the FIFO, opening its writing end below lets it go and the test fails
  // instead of hanging.
  auto read = std::async(std::launch::async, [&] {
    return std::vector<std::string>{ReadFigure(fifo).error(), ReadTemplate(fifo).error(),
                                    ReadChoices(fifo, human, 8).error(), ReadBvh(fifo).error(),
                                    scan::ScanImageFile(fifo, options).error()};
  });
  if (read.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "a reader blocked on the FIFO";
    for (int k = 0; k < 5 && read.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready; ++k) {
      const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (writer >= 0) ::close(writer);
    }
  }
  for (const std::string& error : read.get()) EXPECT_EQ(error, fifo + ": is a pipe (FIFO), not a file");
}

// The bound holds for what is read, not only for the size reported up front: /proc files say they are 0 bytes.
TEST(LimitsTest, ReadFileBoundedStopsAtTheBoundWhileReading) {
  struct stat s {};
  ASSERT_EQ(::stat("/proc/self/maps", &s), 0);
  ASSERT_EQ(s.st_size, 0);
  EXPECT_EQ(ReadFileBounded("/proc/self/maps", 16).error(),
            "/proc/self/maps: the file grew past 16 bytes while it was read; at most 16 are read");
  Result<std::string> whole = ReadFileBounded("/proc/self/maps", 1 << 20);
  ASSERT_TRUE(whole.ok()) << whole.error();
  EXPECT_GT(whole->size(), 16u);
  // At the bound exactly: read whole.
  testing::TempDir dir;
  const std::string path = dir.Write("sixteen.txt", "0123456789abcdef");
  EXPECT_EQ(*ReadFileBounded(path, 16), "0123456789abcdef");
  EXPECT_EQ(ReadFileBounded(path, 15).error(), path + ": the file is 16 bytes; at most 15 are read");
}

Result<Skeleton> LoadSkeletonText(const std::string& text) {
  Result<RawTemplate> raw = ParseTemplate(text, "t.json");
  if (!raw) return Error{raw.error()};
  return BuildSkeleton(*raw, "t.json");
}

// Issue 13: nlohmann keeps the last of two equal keys and says nothing. ParseJson refuses the second, by line and
// column, for every JSON reader.
TEST(LimitsTest, KeysGivenTwiceInEveryJsonFile) {
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  EXPECT_EQ(
      ParseFigure("{\"keysketch_figure\": 1,\n \"joints\": [],\n \"joints\": [], \"bones\": []}", "f.json").error(),
      "f.json:3:2: key \"joints\" appears twice in one object; give it once");
  std::string human_text = ReadFileBounded(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json", 1 << 20).value();
  human_text.replace(human_text.find("\"name\""), 6, "\"name\": \"x\", \"name\"");
  EXPECT_THAT(ParseTemplate(human_text, "t.json").error(), HasSubstr(": key \"name\" appears twice in one object"));
  EXPECT_EQ(ParseChoices(R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 0, "pins": {"neck": "away",)"
                         "\n\t\"neck\": \"away\"}}]})",
                         "c.json", human, 1)
                .error(),
            "c.json:2:2: key \"neck\" appears twice in one object; give it once");
  EXPECT_THAT(ParsePosesJoints(R"({"keysketch_poses": 1, "keysketch_poses": 1})", "p.json", human).error(),
              HasSubstr("p.json:1:24: key \"keysketch_poses\" appears twice"));
  EXPECT_THAT(ParseProject(R"({"a": {"b": 1, "c": {"b": 2}, "b": 3}})", "x.keysketch", KEYSKETCH_TEMPLATE_DIR).error(),
              HasSubstr("x.keysketch:1:31: key \"b\" appears twice"));
  EXPECT_THAT(ParseMocapMap(R"({"name": "a", "name": "b"})", "m.json").error(), HasSubstr("m.json:1:15: key \"name\""));
  // The same key in different objects is no duplicate; neither is a key's text appearing as a string value.
  EXPECT_TRUE(ParseJson(R"({"a": "b", "b": {"a": "a"}, "c": [{"a": 1}, {"a": 2}]})", "ok.json").ok());
}

// Issue 13: a million-digit number gave a one-megabyte "line", and BVH messages embedded raw control bytes. What a
// message quotes of a file is cut at 60 characters and escaped.
TEST(LimitsTest, MessagesQuoteShortAndEscaped) {
  EXPECT_EQ(ForMessage(std::string(100, 'a')), std::string(60, 'a') + "…");
  EXPECT_EQ(ForMessage(std::string(60, 'a')), std::string(60, 'a'));
  EXPECT_EQ(ForMessage("é" + std::string(70, 'e'), 2), "ée…");  // a UTF-8 sequence is one character, never split
  EXPECT_EQ(QuoteForMessage("a\nb\x1b[31m\x7f"), "'a\\nb\\x1b[31m\\x7f'");
  const std::string digits = "1" + std::string(1'000'000, '0');
  const std::string error = ParseFigure("{\"joints\": [[" + digits + ", 0]]}", "d.json").error();
  EXPECT_EQ(error, "d.json:1:14: number 1" + std::string(59, '0') + "… is out of range (not a finite number)");
  // nlohmann quotes what it last read: here a string of 100,000 characters, a control character at its end.
  const std::string long_string = "{\"joints\": [[\"" + std::string(100'000, 's') + "\x01\"]]}";
  EXPECT_EQ(ParseFigure(long_string, "m.json").error(),
            "m.json:1:100015: not valid JSON: syntax error while parsing value - invalid string: control character "
            "U+0001 (SOH) must be escaped to \\u0001; last read: '\"" +
                std::string(59, 's') + "…'");
  EXPECT_EQ(ParseBvh("HIERARCHY\nROOT Hips\x1b[31m\nOFFSET 0 0 0", "b.bvh").error(),
            "b.bvh:3: expected '{' after ROOT Hips\\x1b[31m, found 'OFFSET'");
  EXPECT_EQ(ParseBvh(std::string(100, 'A'), "b.bvh").error(),
            "b.bvh:1: expected HIERARCHY at the start, found '" + std::string(60, 'A') + "…'");
  const std::string key(1000, 'k');
  EXPECT_EQ(ParseFigure("{\"" + key + "\": 1}", "k.json").error(),
            "k.json: /" + std::string(60, 'k') + "…: unknown field");
}

// Issue 13: magnitudes that overflow on the way (a bone of 1e308, a joint at 1e308) are refused where they stand,
// and nothing non-finite is written: a poses file refuses NaN before nlohmann would write it as null, an export a
// key whose rotation or length overflowed.
TEST(LimitsTest, MagnitudesAndNumbersWritten) {
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  EXPECT_THAT(
      ParseFigure(R"({"keysketch_figure": 1, "joints": [[1e8, -1e8], [100000001, 0]], "bones": []})", "f.json").error(),
      HasSubstr("f.json: /joints/1/0: 100000001 is out of range: a drawn coordinate (pixels) is at most 1e+08"));
  json t = json::parse(*ReadFileBounded(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json", 1 << 20));
  t["bones"][0]["length"] = kMaxBoneLength;
  t["bones"][1]["length"] = kMinBoneLength;
  EXPECT_TRUE(LoadSkeletonText(t.dump()).ok());
  t["bones"][0]["length"] = 1.000001e6;
  EXPECT_THAT(LoadSkeletonText(t.dump()).error(), HasSubstr("/bones/0/length: length 1000001 is out of range"));
  t["bones"][0]["length"] = 9.9e-7;
  EXPECT_THAT(LoadSkeletonText(t.dump()).error(), HasSubstr("/bones/0/length: length 9.9e-07 is out of range"));

  Poses poses;
  PosedKeyframe& key = poses.keyframes.emplace_back();
  key.pins.assign(human.bone_count(), Pin::kFree);
  key.signs.assign(human.bone_count(), false);
  key.joints.assign(human.joint_count(), Eigen::Vector3d::Zero());
  const int head = human.FindJoint("head");
  key.joints[head].y() = kMaxPoseCoordinate;
  EXPECT_TRUE(PosesToJson(human, poses, "p.json").ok());
  key.joints[head].y() = std::nan("");
  EXPECT_EQ(PosesToJson(human, poses, "p.json").error(),
            "p.json: /keyframes/0/joints/head/1: nan is not a finite number; refused rather than written as null");
  key.signs.pop_back();  // a programmer's error, not a file's: stopped with a message, not written out of bounds
  EXPECT_DEATH((void)PosesToJson(human, poses, "p.json"), "a sign and a pin per bone");

  // Joints within the limits, scaled by 1e300 to export units: the key's root lands at 1e300 and its bones are
  // 1e299 long, past what the in-betweens can be formed from.
  std::vector<Eigen::Vector3d> joints(human.joint_count(), Eigen::Vector3d::Zero());
  for (int j = 0; j < human.joint_count(); ++j) joints[j] = Eigen::Vector3d(0.1 * j, 0.01 * j * j + 1, 0);
  animate::AnimationOptions scaled;
  scaled.scale = 1e300;
  scaled.place_on_ground = false;
  EXPECT_EQ(animate::MakeAnimation(human, {joints, joints}, scaled).error(),
            "keyframe 1: the root's position is not a finite number within ±1e15 in export units (the joints are "
            "too far apart, or too close together, to export)");
  scaled.scale = 1;
  EXPECT_TRUE(animate::MakeAnimation(human, {joints, joints}, scaled).ok());
}

// A PNG whose header claims 4294967295 × 4294967295 pixels: refused from the header with the exact count. The
// product once overflowed a signed 64-bit count (undefined behaviour, reported by UBSan in the image fuzz target
// on a hand-made input; fuzz/regressions/scan_image/).
TEST(LimitsTest, ImagePixelsFromAPngHeaderOfTheLargestSides) {
  const std::string png = "\x89PNG\r\n\x1A\n" + std::string("\0\0\0\x0DIHDR", 8) + std::string(8, '\xFF') +
                          std::string(5, '\0') + std::string(4, '\0') + std::string("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
  scan::ScanOptions options;
  options.joint_count = 15;
  // The wording is the scan reader's; what matters is that the header refuses it (an overflowed count would let
  // it through to the decoder, which says "not a readable ... image").
  EXPECT_THAT(scan::ScanImageBytes(png, "huge.png", options).error(),
              ::testing::AllOf(
                  ::testing::StartsWith("huge.png: the image "),
                  HasSubstr("18446744065119617025 pixels, over the limit of " + std::to_string(options.max_pixels))));
}

// A chain template of `joints` joints: j0 - j1 - ... with unit bones.
std::string ChainTemplate(int joints) {
  json j = {{"keysketch_template", 1}, {"name", "chain"}, {"root", "j0"}};
  for (int i = 0; i < joints; ++i) j["joints"].push_back("j" + std::to_string(i));
  for (int i = 1; i < joints; ++i) {
    j["bones"].push_back({{"name", "b" + std::to_string(i)},
                          {"parent", "j" + std::to_string(i - 1)},
                          {"child", "j" + std::to_string(i)},
                          {"length", 1.0}});
  }
  return j.dump();
}

std::string TemplateError(const std::string& text) {
  Result<RawTemplate> raw = ParseTemplate(text, "t.json");
  if (!raw) return raw.error();
  Result<Skeleton> skeleton = BuildSkeleton(*raw, "t.json");
  return skeleton ? "" : skeleton.error();
}

TEST(LimitsTest, JointsPerTemplate) {
  EXPECT_EQ(TemplateError(ChainTemplate(kMaxTemplateJoints)), "");
  EXPECT_EQ(TemplateError(ChainTemplate(kMaxTemplateJoints + 1)),
            "t.json: /joints: " + std::to_string(kMaxTemplateJoints + 1) + " joints; at most " +
                std::to_string(kMaxTemplateJoints));
}

// A zig-zag figure of `joints` joints, 10 px apart, joined in a chain.
std::string ChainFigure(int joints) {
  json j = {{"keysketch_figure", 1}, {"joints", json::array()}, {"bones", json::array()}};
  for (int i = 0; i < joints; ++i) j["joints"].push_back({10.0 * i, 10.0 * (i % 2)});
  for (int i = 1; i < joints; ++i) j["bones"].push_back({i - 1, i});
  return j.dump();
}

TEST(LimitsTest, JointsPerFigure) {
  EXPECT_TRUE(ParseFigure(ChainFigure(kMaxFigureJoints), "f.json").ok());
  EXPECT_EQ(ParseFigure(ChainFigure(kMaxFigureJoints + 1), "f.json").error(),
            "f.json: /joints: " + std::to_string(kMaxFigureJoints + 1) + " joints; at most " +
                std::to_string(kMaxFigureJoints));
}

// A poses file of `keyframes` keyframes of `human`, every joint at its own place.
std::string PosesFile(const Skeleton& human, int keyframes) {
  json key;
  for (int j = 0; j < human.joint_count(); ++j) key["joints"][human.joint_names[j]] = {0.1 * j, 0.2 * j, 0.0};
  json poses = {{"keysketch_poses", 1}, {"template", "human"}, {"keyframes", json::array()}};
  for (int k = 0; k < keyframes; ++k) poses["keyframes"].push_back(key);
  return poses.dump();
}

TEST(LimitsTest, KeyframesPerPosesFile) {
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  Result<std::vector<std::vector<Eigen::Vector3d>>> at =
      ParsePosesJoints(PosesFile(human, kMaxKeyframes), "p.json", human);
  ASSERT_TRUE(at.ok()) << at.error();
  EXPECT_EQ(at->size(), static_cast<size_t>(kMaxKeyframes));
  EXPECT_EQ(ParsePosesJoints(PosesFile(human, kMaxKeyframes + 1), "p.json", human).error(),
            "p.json: /keyframes: " + std::to_string(kMaxKeyframes + 1) + " keyframes; at most " +
                std::to_string(kMaxKeyframes));
}

TEST(LimitsTest, KeyframesPerChoicesFile) {
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  json choices = {{"keysketch_choices", 1}, {"keyframes", json::array()}};
  for (int k = 0; k < kMaxKeyframes; ++k) choices["keyframes"].push_back({{"keyframe", k}});
  EXPECT_TRUE(ParseChoices(choices.dump(), "c.json", human, kMaxKeyframes).ok());
  choices["keyframes"].push_back({{"keyframe", kMaxKeyframes}});
  EXPECT_EQ(ParseChoices(choices.dump(), "c.json", human, kMaxKeyframes + 1).error(),
            "c.json: /keyframes: " + std::to_string(kMaxKeyframes + 1) + " keyframes; at most " +
                std::to_string(kMaxKeyframes));
}

TEST(LimitsTest, KeyframesAndFramesPerAnimation) {
  animate::AnimationOptions options;
  std::string error;
  EXPECT_TRUE(options.Validate(kMaxKeyframes, &error)) << error;
  EXPECT_FALSE(options.Validate(kMaxKeyframes + 1, &error));
  EXPECT_EQ(error, std::to_string(kMaxKeyframes + 1) + " keyframes; at most " + std::to_string(kMaxKeyframes) +
                       " are exported");
  // Keys every frame_step frames: the last key at frame_step × (keys − 1), computed without overflow.
  options.frame_step = kMaxAnimationFrames;
  EXPECT_TRUE(options.Validate(2, &error)) << error;
  EXPECT_FALSE(options.Validate(3, &error));
  EXPECT_EQ(error, "a key at frame " + std::to_string(2LL * kMaxAnimationFrames) + " is over the limit of " +
                       std::to_string(kMaxAnimationFrames) + " frames per animation");
  options.frame_step = 2'000'000'000;  // × 7 does not fit in an int
  EXPECT_FALSE(options.Validate(8, &error));
  EXPECT_EQ(error, "a key at frame 14000000000 is over the limit of " + std::to_string(kMaxAnimationFrames) +
                       " frames per animation");
  options.key_frames = {0, kMaxAnimationFrames};
  EXPECT_TRUE(options.Validate(2, &error)) << error;
  options.key_frames = {0, kMaxAnimationFrames + 1};
  EXPECT_FALSE(options.Validate(2, &error));
  EXPECT_THAT(error, HasSubstr("a key at frame " + std::to_string(kMaxAnimationFrames + 1) + " is over the limit"));
}

// 1e999 is JSON syntax but no finite double; each reader refuses it at its line and column.
TEST(LimitsTest, NonFiniteNumbersInEveryJsonFile) {
  const Skeleton human = *LoadSkeleton("human", KEYSKETCH_TEMPLATE_DIR);
  const std::string out_of_range = "number 1e999 is out of range (not a finite number)";
  std::string chain = ChainTemplate(3);
  chain.replace(chain.find("1.0"), 3, "1e999");
  EXPECT_THAT(TemplateError(chain), ::testing::StartsWith("t.json:1:"));
  EXPECT_THAT(TemplateError(chain), HasSubstr(out_of_range));
  std::string figure = ChainFigure(3);
  figure.replace(figure.find("10.0"), 4, "-1e999");
  EXPECT_THAT(ParseFigure(figure, "f.json").error(), HasSubstr("number -1e999 is out of range (not a finite number)"));
  std::string poses = PosesFile(human, 2);
  poses.insert(poses.rfind('[') + 1, "1e999, ");
  EXPECT_THAT(ParsePosesJoints(poses, "p.json", human).error(),
              ::testing::AllOf(::testing::StartsWith("p.json:1:"), HasSubstr(out_of_range)));
  EXPECT_THAT(
      ParseChoices(R"({"keysketch_choices": 1, "keyframes": [{"keyframe": 1e999}]})", "c.json", human, 8).error(),
      ::testing::AllOf(::testing::StartsWith("c.json:1:"), HasSubstr(out_of_range)));
  EXPECT_THAT(ParseMocapMap(R"({"metres_per_unit": 1e999})", "m.json").error(),
              ::testing::AllOf(::testing::StartsWith("m.json:1:"), HasSubstr(out_of_range)));
}

TEST(LimitsTest, NonFiniteNumbersInBvh) {
  const std::string clip =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n"
      " }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n1 2 3\n";
  ASSERT_TRUE(ParseBvh(clip, "c.bvh").ok());
  for (const char* bad : {"nan", "-inf", "1e999", "infinity"}) {
    std::string offset = clip;
    offset.replace(offset.find("OFFSET 0 1 0") + 9, 1, bad);
    EXPECT_EQ(ParseBvh(offset, "c.bvh").error(),
              "c.bvh:8: OFFSET of End Site of a: '" + std::string(bad) + "' is not a finite number");
    std::string motion = clip;
    motion.replace(motion.rfind("2"), 1, bad);
    EXPECT_EQ(ParseBvh(motion, "c.bvh").error(),
              "c.bvh:14: frame 1: '" + std::string(bad) + "' is not a finite number");
  }
}

}  // namespace
}  // namespace keysketch::io
