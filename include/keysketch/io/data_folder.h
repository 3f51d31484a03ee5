// Where KeySketch's own files are: the folder holding templates/, data/ (bone maps) and examples/. An installed
// program finds them in <prefix>/share/keysketch beside its bin/ folder; a program run from its build tree, in the
// source tree it was built from.
#pragma once

#include <string>

namespace keysketch::io {

std::string DataFolder();

// Where the artist keeps templates of their own characters: $XDG_DATA_HOME/keysketch/templates, else
// ~/.local/share/keysketch/templates (the XDG base directory rule that Krita, Inkscape and OpenToonz's Linux builds
// follow for user data). Empty when neither XDG_DATA_HOME nor HOME is set. The folder need not exist.
std::string UserTemplateFolder();

}  // namespace keysketch::io
