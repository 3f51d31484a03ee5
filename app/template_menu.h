// The Template menu: whether the project's template follows the drawings (the one they fit) or is the artist's
// choice, and which it is; with a status-bar label naming the template in use, as the project's other settings are
// shown beside the work.
#pragma once

#include <functional>

class QMenuBar;
class QStatusBar;

namespace keysketch::app {

class Document;

// What the menu asks of the window: a template file to open, or one to make from the current keyframe.
struct TemplateFileActions {
  std::function<void()> open_file, make_from_keyframe;
};

// Adds the menu to `bar` and the label to `status`, both kept up to date with the document. The actions are named
// template-auto, template-NAME (one per template, bundled then the artist's own), template-file (the artist's own template file) and
// template-from-keyframe.
void AddTemplateMenu(QMenuBar* bar, QStatusBar* status, Document* document, const TemplateFileActions& files);

}  // namespace keysketch::app
