// Writing a file so that a failure never leaves a half-written one under its name.
#pragma once

#include <string>

#include "keysketch/core/result.h"

namespace keysketch::io {

// Writes `bytes` to `path` + ".tmp", flushes it to the disk and renames it over `path`, so a process killed or a
// machine stopped at any moment leaves the old file or the new one. On failure the temporary is removed and the
// message names the file: "anim.glb: cannot write the file (Permission denied)". A link is followed (the file it
// names is replaced, the link stays); a device or a pipe (/dev/stdout) is written in place.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace keysketch::io
