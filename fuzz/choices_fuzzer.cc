// Choices files (docs/choices.md) for eight keyframes of `human`: every choice read names real joints and bones.
#include "fuzz_support.h"
#include "keysketch/io/choices_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  constexpr int kKeyframes = 8;
  const Skeleton& human = fuzz::Human();
  Result<std::vector<KeyframeChoice>> choices =
      io::ParseChoices(fuzz::Text(data, size), "fuzz.json", human, kKeyframes);
  if (!choices) {
    KEYSKETCH_FUZZ_CHECK(!choices.error().empty() && choices.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(choices->size() == kKeyframes);
  for (const KeyframeChoice& c : *choices) {
    if (c.labeling) {
      KEYSKETCH_FUZZ_CHECK(static_cast<int>(c.labeling->size()) == human.joint_count());
      for (int j : *c.labeling) KEYSKETCH_FUZZ_CHECK(j >= 0 && j < human.joint_count());
    }
    KEYSKETCH_FUZZ_CHECK(c.pins.empty() || static_cast<int>(c.pins.size()) == human.bone_count());
  }
  return 0;
}
