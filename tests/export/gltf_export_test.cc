// The glTF files' structure; the Khronos validator and Blender check them for real (tests/clients).
#include "keysketch/io/gltf_export.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <random>

#include "keysketch/animate/inbetween.h"

#include "synthetic.h"

namespace keysketch::io {
namespace {

animate::Animation Make(animate::RootPath path) {
  const Skeleton s = testing::LoadBundled("human");
  std::mt19937 random(21);
  std::vector<std::vector<Eigen::Vector3d>> keys;
  for (int k = 0; k < 4; ++k) keys.push_back(testing::RandomStandingHuman(s, &random, 1.5));
  animate::AnimationOptions options;
  options.root_path = path;
  Result<animate::Animation> a = animate::MakeAnimation(s, keys, options);
  EXPECT_TRUE(a) << a.error();
  return *a;
}

TEST(GltfExportTest, TextFileHasTheRigTheSkinAndKeyTimes) {
  Result<std::string> bytes =
      AnimationToGltf(Make(animate::RootPath::kSpline), GltfContainer::kText, GltfOptions{GltfSamples::kKeys});
  ASSERT_TRUE(bytes) << bytes.error();
  const nlohmann::json j = nlohmann::json::parse(*bytes);
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["nodes"].size(), 1 + 14 + 5 + 1u);  // root, bones, leaf ends, the stick mesh
  EXPECT_EQ(j["nodes"][0]["name"], "pelvis");
  EXPECT_EQ(j["skins"][0]["joints"].size(), 20u);
  EXPECT_EQ(j["nodes"][20]["skin"], 0);
  EXPECT_EQ(j["scenes"][0]["nodes"], nlohmann::json({0, 20}));
  const auto& sticks = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(j["accessors"][sticks["attributes"]["POSITION"].get<int>()]["count"], 14 * 8);
  EXPECT_EQ(j["accessors"][sticks["indices"].get<int>()]["count"], 14 * 36);
  const auto& animation = j["animations"][0];
  const auto& times = j["accessors"][animation["samplers"][0]["input"].get<int>()];
  EXPECT_EQ(times["count"], 4);
  EXPECT_NEAR(times["max"][0].get<double>(), 36 / 24.0, 1e-6);
  int cubic = 0;
  for (const auto& sampler : animation["samplers"]) cubic += sampler["interpolation"] == "CUBICSPLINE";
  EXPECT_EQ(cubic, 1) << "the root's translation";
  EXPECT_EQ(animation["extras"]["keysketch"]["key_frames"], nlohmann::json({0, 12, 24, 36}));
  EXPECT_EQ(std::string(j["buffers"][0]["uri"]).rfind("data:application/octet-stream;base64,", 0), 0u);
}

TEST(GltfExportTest, AdaptiveSamplesKeepTheKeysAndBoundTheTurns) {
  const animate::Animation a = Make(animate::RootPath::kSpline);
  const std::vector<double> frames = GltfSampleFrames(a, GltfOptions{});
  for (int f : a.key_frames) EXPECT_NE(std::find(frames.begin(), frames.end(), f), frames.end());
  EXPECT_GT(frames.size(), a.key_frames.size());
  for (size_t i = 1; i < frames.size(); ++i) {
    ASSERT_GT(frames[i], frames[i - 1]);
    EXPECT_EQ(frames[i], std::round(frames[i])) << "whole frames only";
    if (frames[i] - frames[i - 1] == 1) continue;  // a joint turning faster than 10° a frame: every frame
    const animate::AnimationPose p0 = animate::SampleAnimation(a, frames[i - 1]),
                                 p1 = animate::SampleAnimation(a, frames[i]);
    for (size_t b = 0; b < p0.bone_rotation.size(); ++b) {
      const double turn = 2 * std::acos(std::min(1.0, std::abs(p0.bone_rotation[b].dot(p1.bone_rotation[b]))));
      // Whole frames round the even split, so allow what one frame's rounding adds.
      EXPECT_LT(turn, 10.5 * M_PI / 180) << "between frames " << frames[i - 1] << " and " << frames[i];
    }
  }
  const std::vector<double> all = GltfSampleFrames(a, GltfOptions{GltfSamples::kEveryFrame});
  EXPECT_EQ(all.size(), size_t(a.key_frames.back() - a.key_frames.front() + 1));
}

TEST(GltfExportTest, BinaryFileIsGlb) {
  Result<std::string> bytes = AnimationToGltf(Make(animate::RootPath::kLinear), GltfContainer::kBinary);
  ASSERT_TRUE(bytes) << bytes.error();
  ASSERT_GT(bytes->size(), 20u);
  EXPECT_EQ(bytes->substr(0, 4), "glTF");
  uint32_t length = 0;
  std::memcpy(&length, bytes->data() + 8, 4);
  EXPECT_EQ(length, bytes->size());
  EXPECT_EQ(bytes->size() % 4, 0u);
}

}  // namespace
}  // namespace keysketch::io
