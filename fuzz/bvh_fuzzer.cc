// BVH motion capture: a clip that reads gives finite-sized forward kinematics and writes back (WriteBvh) to the
// same clip exactly, as io/bvh.h promises; anything else gives one error line.
#include "fuzz_support.h"
#include "keysketch/io/bvh.h"

namespace {

bool SameClip(const keysketch::io::BvhClip& a, const keysketch::io::BvhClip& b) {
  if (a.joints.size() != b.joints.size() || a.frame_time_s != b.frame_time_s || a.motion != b.motion) return false;
  for (size_t j = 0; j < a.joints.size(); ++j) {
    const auto &x = a.joints[j], &y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || x.offset != y.offset || x.channels != y.channels ||
        x.first_channel != y.first_channel || x.end_site != y.end_site) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  Result<io::BvhClip> clip = io::ParseBvh(fuzz::Text(data, size), "fuzz.bvh");
  if (!clip) {
    KEYSKETCH_FUZZ_CHECK(!clip.error().empty() && clip.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(static_cast<int>(clip->joints.size()) <= kMaxBvhJoints);
  for (int frame = 0; frame < std::min(clip->frame_count(), 2); ++frame) {
    KEYSKETCH_FUZZ_CHECK(io::BvhWorldPositions(*clip, frame).size() == clip->joints.size());
  }
  Result<io::BvhClip> again = io::ParseBvh(io::WriteBvh(*clip), "again.bvh");
  KEYSKETCH_FUZZ_CHECK(again.ok());
  KEYSKETCH_FUZZ_CHECK(SameClip(*clip, *again));
  return 0;
}
