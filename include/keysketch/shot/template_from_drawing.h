// A character's own template from one drawing of it in its rest pose, limbs apart (docs/templates.md): what
// `keysketch template from-drawing` writes and the app's Template › New Template From Keyframe makes.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/template_file.h"

namespace keysketch {

struct TemplateFromDrawing {
  Skeleton base;                     // the bundled template the drawing's tree was matched to
  Skeleton made;                     // the template made, as it loads
  std::string template_text;         // its template file
  std::string prior_text;            // its learned prior (the base's, flat for extra bones); empty: the base has none
  std::vector<double> lengths;       // each of the base's bones' length, as drawn
  std::vector<io::ExtraBone> extra;  // the bones beyond the base's tree (extra_1, …), in the order they hang from it
  // "extra_1 from l_hip, extra_2 from extra_1": the extra bones, for a message; empty when there are none.
  std::string ExtraNames() const;
};

// The template named `name` (io::IsTemplateName) from the rest drawing `rest`, matched against the bundled
// templates in `template_dir`; `source` names the drawing in messages and the template's description. Fails, saying
// why, when the drawing fits no bundled template even without one or two of its limbs.
Result<TemplateFromDrawing> MakeTemplateFromDrawing(const Figure& rest, const std::string& source,
                                                    const std::string& name, const std::string& template_dir);

}  // namespace keysketch
