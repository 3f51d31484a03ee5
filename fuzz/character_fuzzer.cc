// glTF characters (export --rig): a file that reads gives a skeleton listed parents first with finite, uniformly
// scaled rest transforms; anything else gives one error line. Files naming other files are refused here.
#include <cmath>

#include "fuzz_support.h"
#include "keysketch/io/gltf_character.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  Result<std::vector<io::GltfSkeletonNode>> nodes = io::ParseGltfSkeleton(fuzz::Text(data, size), "fuzz.glb");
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
  return 0;
}
