// Poses files (docs/poses.md) as `keysketch export` reads them for `human`, and the export of what was read: an
// animation, BVH and glTF, or one error line — never a crash on joints that are coincident, huge or degenerate.
#include "fuzz_support.h"
#include "keysketch/animate/animation.h"
#include "keysketch/io/bvh_export.h"
#include "keysketch/io/gltf_export.h"
#include "keysketch/io/poses_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  const Skeleton& human = fuzz::Human();
  Result<std::vector<std::vector<Eigen::Vector3d>>> joints =
      io::ParsePosesJoints(fuzz::Text(data, size), "fuzz.json", human);
  if (!joints) {
    KEYSKETCH_FUZZ_CHECK(!joints.error().empty() && joints.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(!joints->empty() && joints->size() <= static_cast<size_t>(kMaxKeyframes));
  Result<animate::Animation> animation = animate::MakeAnimation(human, *joints, animate::AnimationOptions{});
  if (!animation) return 0;
  (void)io::AnimationToBvh(*animation);
  (void)io::AnimationToGltf(*animation, io::GltfContainer::kBinary, io::GltfOptions{});
  return 0;
}
