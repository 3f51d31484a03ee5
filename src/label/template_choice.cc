#include "keysketch/label/template_choice.h"

#include "keysketch/label/figure_difference.h"
#include "keysketch/label/labeling.h"

namespace keysketch {
namespace {

// Why `figure` does not fit `skeleton`, as a person would say it; empty when it fits.
std::string Misfit(const Skeleton& skeleton, const Figure& figure) {
  const std::vector<FigureDifference> differences = CompareWithTemplate(skeleton, figure);
  if (!differences.empty()) return differences.front().message;
  if (EnumerateLabelings(skeleton, figure, "").ok()) return "";
  // The trees match limb by limb yet no labeling exists: say what the labeler says, without the file.
  return "its joints cannot be matched to the template's";
}

}  // namespace

bool TriedBefore(const Skeleton& a, const Skeleton& b) {
  if ((a.name == "human") != (b.name == "human")) return a.name == "human";
  return a.joint_count() > b.joint_count();
}

std::string TemplateMisfit(const Skeleton& skeleton, const std::vector<Figure>& figures,
                           const std::vector<std::string>& names) {
  KS_CHECK(names.size() == figures.size(), "one name per figure");
  for (size_t f = 0; f < figures.size(); ++f) {
    if (std::string misfit = Misfit(skeleton, figures[f]); !misfit.empty()) return names[f] + ": " + misfit;
  }
  return "";
}

Result<int> ChooseTemplate(const std::vector<const Skeleton*>& templates, const std::vector<Figure>& figures,
                           const std::vector<std::string>& names) {
  KS_CHECK(!templates.empty(), "ChooseTemplate needs a template to choose from");
  std::string why;
  for (size_t t = 0; t < templates.size(); ++t) {
    const std::string misfit = TemplateMisfit(*templates[t], figures, names);
    if (misfit.empty()) return static_cast<int>(t);
    why += (why.empty() ? "" : "; ") + templates[t]->name + ": " + misfit;
  }
  return Error{"the drawings fit no template (" + why + ")"};
}

}  // namespace keysketch
