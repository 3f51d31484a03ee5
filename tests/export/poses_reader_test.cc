#include "keysketch/io/poses_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "synthetic.h"

namespace keysketch::io {
namespace {

class PosesReaderTest : public ::testing::Test {
 protected:
  std::string Write(const nlohmann::json& j) {
    const std::string path =
        (std::filesystem::temp_directory_path() / ("poses_reader_test_" + std::to_string(::getpid()) + ".json"))
            .string();
    std::ofstream(path) << j.dump();
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }
  nlohmann::json Valid() const {
    nlohmann::json joints;
    for (size_t j = 0; j < human_.joint_names.size(); ++j) joints[human_.joint_names[j]] = {0.1 * j, 1.0, -0.5};
    return {{"keysketch_poses", 1}, {"template", "human"}, {"keyframes", {{{"joints", joints}}, {{"joints", joints}}}}};
  }
  Skeleton human_ = testing::LoadBundled("human");
  std::vector<std::string> paths_;
};

TEST_F(PosesReaderTest, ReadsTemplateAndJointsInTemplateOrder) {
  const std::string path = Write(Valid());
  Result<std::string> name = ReadPosesTemplateName(path);
  ASSERT_TRUE(name) << name.error();
  EXPECT_EQ(*name, "human");
  Result<std::vector<std::vector<Eigen::Vector3d>>> keys = ReadPosesJoints(path, human_);
  ASSERT_TRUE(keys) << keys.error();
  ASSERT_EQ(keys->size(), 2u);
  EXPECT_TRUE((*keys)[1][3].isApprox(Eigen::Vector3d(0.3, 1.0, -0.5)));
}

TEST_F(PosesReaderTest, RefusesBadFiles) {
  nlohmann::json j = Valid();
  j["keyframes"][1]["joints"].erase("l_wrist");
  EXPECT_NE(ReadPosesJoints(Write(j), human_).error().find("/keyframes/1/joints/l_wrist: missing"), std::string::npos);
  j = Valid();
  j["keyframes"][0]["joints"]["tail"] = {0, 0, 0};
  EXPECT_NE(ReadPosesJoints(Write(j), human_).error().find("unknown joint"), std::string::npos);
  j = Valid();
  j["keyframes"][0]["joints"]["head"] = {0, 0};
  EXPECT_NE(ReadPosesJoints(Write(j), human_).error().find("/keyframes/0/joints/head: expected 3 numbers"),
            std::string::npos);
  j = Valid();
  j["keysketch_poses"] = 2;
  EXPECT_NE(ReadPosesTemplateName(Write(j)).error().find("version 2"), std::string::npos);
  j = Valid();
  j["keyframes"] = nlohmann::json::array();
  EXPECT_NE(ReadPosesJoints(Write(j), human_).error().find("no keyframes"), std::string::npos);
}

}  // namespace
}  // namespace keysketch::io
