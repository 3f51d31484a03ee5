// Where KeySketch's own files are: the folder holding templates/, data/ (bone maps) and examples/. An installed
// program finds them in <prefix>/share/keysketch beside its bin/ folder; a program run from its build tree, in the
// source tree it was built from.
#pragma once

#include <string>

namespace keysketch::io {

std::string DataFolder();

}  // namespace keysketch::io
