// Writing a file so that a failure never leaves a half-written one under its name.
#pragma once

#include <string>

#include "keysketch/core/result.h"

namespace keysketch::io {

// Writes `bytes` to `path` + ".tmp" and renames it over `path`. On failure nothing is left behind and the message
// names the file: "anim.glb: cannot write the file (Permission denied)". A `path` that exists and is not a
// regular file or a folder (a device such as /dev/stdout, a pipe, a link) is written in place instead.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace keysketch::io
