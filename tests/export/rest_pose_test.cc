// The template's rest_pose block: read, validated, refused with a message naming the place.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "keysketch/core/skeleton_builder.h"
#include "keysketch/io/template_file.h"

namespace keysketch::io {
namespace {

nlohmann::json Human() {
  std::ifstream in(std::string(KEYSKETCH_TEMPLATE_DIR) + "/human.json");
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

// The error building `j` gives, or "" when it builds.
std::string ErrorOf(const nlohmann::json& j) {
  Result<RawTemplate> raw = ParseTemplate(j.dump(), "t.json");
  if (!raw) return raw.error();
  Result<Skeleton> s = BuildSkeleton(*raw, "t.json");
  return s ? "" : s.error();
}

TEST(RestPoseTest, HumanIsATPoseFacingPlusZ) {
  Result<RawTemplate> raw = ParseTemplate(Human().dump(), "human.json");
  ASSERT_TRUE(raw) << raw.error();
  Result<Skeleton> s = BuildSkeleton(*raw, "human.json");
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(s->has_rest_pose);
  EXPECT_TRUE(s->rest_pose.direction[s->FindBone("l_upper_arm")].isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(s->rest_pose.direction[s->FindBone("r_forearm")].isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(s->rest_pose.direction[s->FindBone("l_pelvis")].isApprox(Eigen::Vector3d(1, -0.5, 0).normalized()));
  EXPECT_TRUE(s->rest_pose.bend_axis[s->FindBone("l_shin")].isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(s->rest_pose.bend_axis[s->FindBone("spine")].isZero());
}

TEST(RestPoseTest, IsOptional) {
  nlohmann::json j = Human();
  j.erase("rest_pose");
  Result<RawTemplate> raw = ParseTemplate(j.dump(), "t.json");
  ASSERT_TRUE(raw);
  Result<Skeleton> s = BuildSkeleton(*raw, "t.json");
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->has_rest_pose);
}

TEST(RestPoseTest, BadBlocksAreRefusedWithTheirPlace) {
  struct Case {
    const char* why;
    std::function<void(nlohmann::json&)> edit;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"unknown bone",
       [](auto& j) {
         j["rest_pose"]["directions"]["tail"] = {0, 1, 0};
       },
       "t.json: /rest_pose/directions/tail: unknown bone 'tail'"},
      {"missing bone", [](auto& j) { j["rest_pose"]["directions"].erase("neck"); },
       "t.json: /rest_pose/directions: missing bone 'neck'"},
      {"zero direction",
       [](auto& j) {
         j["rest_pose"]["directions"]["neck"] = {0, 0, 0};
       },
       "t.json: /rest_pose/directions/neck: must be a non-zero finite direction"},
      {"two numbers",
       [](auto& j) {
         j["rest_pose"]["directions"]["neck"] = {0, 1};
       },
       "t.json: /rest_pose/directions/neck: expected 3 numbers"},
      {"axis along the bone",
       [](auto& j) {
         j["rest_pose"]["bend_axes"]["l_forearm"] = {1, 0.1, 0};
       },
       "t.json: /rest_pose/bend_axes/l_forearm: within 10 degrees of the rest direction of 'l_forearm'"},
      {"axis on a root bone",
       [](auto& j) {
         j["rest_pose"]["bend_axes"]["spine"] = {1, 0, 0};
       },
       "t.json: /rest_pose/bend_axes/spine: a bend axis needs a bone with a parent bone"},
      {"typo", [](auto& j) { j["rest_pose"]["direction"] = nlohmann::json::object(); }, "direction"},
      {"no directions", [](auto& j) { j["rest_pose"].erase("directions"); }, "directions"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = Human();
    c.edit(j);
    EXPECT_NE(ErrorOf(j).find(c.message), std::string::npos) << c.why << ": " << ErrorOf(j);
  }
}

}  // namespace
}  // namespace keysketch::io
