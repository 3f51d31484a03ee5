// Template files (docs/templates.md): any text either gives a skeleton that passes validation or one error line.
#include "fuzz_support.h"
#include "keysketch/core/skeleton_builder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  Result<RawTemplate> raw = io::ParseTemplate(fuzz::Text(data, size), "fuzz.json");
  if (!raw) {
    KEYSKETCH_FUZZ_CHECK(!raw.error().empty() && raw.error().find('\n') == std::string::npos);
    return 0;
  }
  Result<Skeleton> skeleton = BuildSkeleton(*raw, "fuzz.json");
  if (!skeleton) {
    KEYSKETCH_FUZZ_CHECK(!skeleton.error().empty() && skeleton.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(skeleton->joint_count() >= 2 && skeleton->joint_count() <= kMaxTemplateJoints);
  return 0;
}
