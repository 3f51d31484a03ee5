// A glTF character's skeleton and skinned mesh as read for retargeting and for the app's view, on a two-bone quad
// written by hand (tests/io/data/skinned-quad.gltf; the Khronos validator reports no error or warning on it): the
// nodes, the triangles, the joints and weights per vertex, and the inverse bind matrices, whose meaning is checked
// independently — skinned in the rest pose, every vertex stays where it is. Broken files: a mesh that reaches past
// its buffer is left out, a node tree with a node of two parents is refused.
#include "keysketch/io/gltf_character.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace keysketch::io {
namespace {

const char* kQuad = KEYSKETCH_SOURCE_DIR "/tests/io/data/skinned-quad.gltf";

std::string QuadText() {
  std::ifstream in(kQuad);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(GltfCharacter, TheSkinnedMeshComesWithItsSkeleton) {
  GltfSkinnedMesh mesh;
  Result<std::vector<GltfSkeletonNode>> nodes = ReadGltfSkeleton(kQuad, &mesh);
  ASSERT_TRUE(nodes) << nodes.error();
  ASSERT_EQ(nodes->size(), 2u) << "the skin's joints, not the mesh's node";
  EXPECT_EQ((*nodes)[0].name, "root");
  EXPECT_EQ((*nodes)[1].name, "child");
  EXPECT_EQ((*nodes)[1].parent, 0);
  ASSERT_EQ(mesh.positions.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[1], (std::array<int, 3>{0, 2, 3}));
  EXPECT_EQ(mesh.joints[2][0], 1);
  EXPECT_FLOAT_EQ(mesh.weights[2][0], 0.75f);
  EXPECT_FLOAT_EQ(mesh.weights[2][1], 0.25f);
  ASSERT_EQ(mesh.inverse_bind.size(), 2u);
  // In the rest pose the skin gives back the bind positions: world(node) · inverse_bind(node) is the identity.
  std::vector<Eigen::Matrix4d> world(2);
  world[0] = Eigen::Matrix4d::Identity();
  world[1] = (Eigen::Translation3d((*nodes)[1].translation) * (*nodes)[1].rotation).matrix();
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector4d p(mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z(), 1);
    Eigen::Vector4d posed = Eigen::Vector4d::Zero();
    for (int c = 0; c < 4; ++c)
      posed += mesh.weights[v][c] * (world[mesh.joints[v][c]] * mesh.inverse_bind[mesh.joints[v][c]] * p);
    EXPECT_LT((posed - p).norm(), 1e-6) << "vertex " << v;
  }
}

TEST(GltfCharacter, AMeshThatReachesPastItsBufferIsLeftOut) {
  GltfSkinnedMesh mesh;
  const std::string text = Replaced(QuadText(), R"("count": 6)", R"("count": 7)");
  Result<std::vector<GltfSkeletonNode>> nodes = ParseGltfSkeleton(text, "quad.gltf", &mesh);
  ASSERT_TRUE(nodes) << nodes.error();
  EXPECT_EQ(nodes->size(), 2u);
  EXPECT_TRUE(mesh.triangles.empty());
  EXPECT_TRUE(mesh.positions.empty());
}

TEST(GltfCharacter, ANodeOfTwoParentsIsRefused) {
  for (const char* node : {R"("name": "child")", R"("name": "quad")"}) {
    const std::string text = Replaced(QuadText(), node, std::string(node) + R"(, "children": [1])");
    Result<std::vector<GltfSkeletonNode>> nodes = ParseGltfSkeleton(text, "quad.gltf");
    ASSERT_FALSE(nodes) << node;
    EXPECT_EQ(nodes.error(), "quad.gltf: node 1 has two parents (a glTF file's nodes form a tree)");
  }
}

// A .gltf whose buffer is another file: read when it is the size it says, refused in one line naming it when it is
// beyond what a character may be (a sparse file: no disk taken) or a FIFO (which would block the read for ever).
TEST(GltfCharacter, ABufferInAnotherFileIsReadWithinTheBound) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "keysketch-gltf-external";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string text = QuadText();
  const size_t uri = text.find("data:application/octet-stream;base64,");
  ASSERT_NE(uri, std::string::npos);
  const size_t end = text.find('"', uri);
  Result<std::vector<GltfSkeletonNode>> inline_nodes = ReadGltfSkeleton(kQuad, nullptr);
  ASSERT_TRUE(inline_nodes) << inline_nodes.error();
  // The buffer's bytes written beside, and the file named in its place.
  GltfSkinnedMesh inline_mesh;
  ASSERT_TRUE(ReadGltfSkeleton(kQuad, &inline_mesh));
  {
    const std::string base64 = text.substr(uri + 37, end - uri - 37);
    static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string bytes;
    int bits = 0, value = 0;
    for (char c : base64) {
      const size_t at = kAlphabet.find(c);
      if (at == std::string::npos) continue;  // '=' padding
      value = (value << 6) | static_cast<int>(at);
      bits += 6;
      if (bits >= 8) bytes.push_back(static_cast<char>((value >> (bits -= 8)) & 0xff));
    }
    std::ofstream(dir / "quad.bin", std::ios::binary) << bytes;
  }
  const std::string external = text.substr(0, uri) + "quad.bin" + text.substr(end);
  std::ofstream(dir / "quad.gltf") << external;
  GltfSkinnedMesh mesh;
  Result<std::vector<GltfSkeletonNode>> nodes = ReadGltfSkeleton((dir / "quad.gltf").string(), &mesh);
  ASSERT_TRUE(nodes) << nodes.error();
  EXPECT_EQ(mesh.positions.size(), inline_mesh.positions.size());
  EXPECT_EQ(mesh.triangles.size(), inline_mesh.triangles.size());

  // Beyond the bound: 600 MB, sparse.
  std::filesystem::resize_file(dir / "quad.bin", 600ll << 20);
  Result<std::vector<GltfSkeletonNode>> big = ReadGltfSkeleton((dir / "quad.gltf").string(), nullptr);
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().find("quad.gltf"), std::string::npos) << big.error();
  EXPECT_NE(big.error().find("quad.bin"), std::string::npos) << big.error();
  EXPECT_EQ(big.error().find('\n'), std::string::npos) << big.error();

  // A FIFO: refused at once.
  std::filesystem::remove(dir / "quad.bin");
  ASSERT_EQ(::mkfifo((dir / "quad.bin").c_str(), 0600), 0);
  Result<std::vector<GltfSkeletonNode>> fifo = ReadGltfSkeleton((dir / "quad.gltf").string(), nullptr);
  ASSERT_FALSE(fifo);
  EXPECT_NE(fifo.error().find("quad.bin"), std::string::npos) << fifo.error();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace keysketch::io
