// Project files (docs/project-file.md), the app's document: a project that reads writes back (ProjectToJson) to
// the same project, as a save must; anything else gives one error line.
#include "fuzz_support.h"
#include "keysketch/io/project_file.h"

namespace {

bool SameProject(const keysketch::io::Project& a, const keysketch::io::Project& b) {
  if (a.template_name != b.template_name || a.fps != b.fps || a.squashiness != b.squashiness ||
      a.optimize != b.optimize || a.longest_lengths != b.longest_lengths || a.keyframes.size() != b.keyframes.size()) {
    return false;
  }
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    const auto &x = a.keyframes[k], &y = b.keyframes[k];
    if (x.frame != y.frame || x.figure.joints_px != y.figure.joints_px || x.figure.bones != y.figure.bones ||
        x.bone_strokes != y.bone_strokes || x.image != y.image || x.labeling != y.labeling) {
      return false;
    }
    // No pins and all-free pins are the same choice.
    for (size_t p = 0; p < std::max(x.pins.size(), y.pins.size()); ++p) {
      const auto free = keysketch::Pin::kFree;
      if ((p < x.pins.size() ? x.pins[p] : free) != (p < y.pins.size() ? y.pins[p] : free)) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  Result<io::Project> project = io::ParseProject(fuzz::Text(data, size), "fuzz.keysketch", KEYSKETCH_TEMPLATE_DIR);
  if (!project) {
    KEYSKETCH_FUZZ_CHECK(!project.error().empty() && project.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(project->keyframes.size() <= static_cast<size_t>(kMaxKeyframes));
  Result<Skeleton> skeleton = io::LoadSkeleton(project->template_name, KEYSKETCH_TEMPLATE_DIR);
  KEYSKETCH_FUZZ_CHECK(skeleton.ok());
  Result<io::Project> again =
      io::ParseProject(io::ProjectToJson(*project, *skeleton), "again.keysketch", KEYSKETCH_TEMPLATE_DIR);
  KEYSKETCH_FUZZ_CHECK(again.ok());
  KEYSKETCH_FUZZ_CHECK(SameProject(*project, *again));
  return 0;
}
