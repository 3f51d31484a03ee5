// glTF characters (export --rig, File › Character in the app): a file that reads gives a skeleton listed parents
// first with finite, uniformly scaled rest transforms, and a skinned mesh whose every index is in range and whose
// weights sum to 1; anything else gives one error line. Files naming other files are refused here.
#include <cmath>

#include "fuzz_support.h"
#include "keysketch/core/limits.h"
#include "keysketch/io/gltf_character.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  io::GltfSkinnedMesh mesh;
  Result<std::vector<io::GltfSkeletonNode>> nodes = io::ParseGltfSkeleton(fuzz::Text(data, size), "fuzz.glb", &mesh);
  if (!nodes) {
    KEYSKETCH_FUZZ_CHECK(!nodes.error().empty() && nodes.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(!nodes->empty());
  for (size_t i = 0; i < nodes->size(); ++i) {
    const io::GltfSkeletonNode& node = (*nodes)[i];
    KEYSKETCH_FUZZ_CHECK(node.parent < static_cast<int>(i));
    KEYSKETCH_FUZZ_CHECK(node.translation.allFinite() && node.rotation.coeffs().allFinite());
    KEYSKETCH_FUZZ_CHECK(std::isfinite(node.scale));
  }
  const int count = static_cast<int>(mesh.positions.size());
  KEYSKETCH_FUZZ_CHECK(mesh.joints.size() == mesh.positions.size() && mesh.weights.size() == mesh.positions.size());
  KEYSKETCH_FUZZ_CHECK(mesh.triangles.size() <= static_cast<size_t>(kMaxGltfPreviewTriangles));
  KEYSKETCH_FUZZ_CHECK(mesh.triangles.empty() || mesh.inverse_bind.size() == nodes->size());
  for (const auto& triangle : mesh.triangles) {
    for (int v : triangle) KEYSKETCH_FUZZ_CHECK(v >= 0 && v < count);
  }
  for (int v = 0; v < count; ++v) {
    KEYSKETCH_FUZZ_CHECK(mesh.positions[v].allFinite() && std::abs(mesh.weights[v].sum() - 1) < 1e-4f);
    for (int j : mesh.joints[v]) KEYSKETCH_FUZZ_CHECK(j >= 0 && j < static_cast<int>(nodes->size()));
  }
  return 0;
}
