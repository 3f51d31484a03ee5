// Writing a file so that a failure never leaves a half-written one under its name.
#pragma once

#include <string>

#include "keysketch/core/result.h"

namespace keysketch::io {

// Writes `bytes` to a new temporary file beside `path` (".NAME.XXXXXX", made with O_EXCL and mode 0600, then given
// the old file's permissions or those of a new file under the umask), flushes it to the disk and renames it over
// `path`, so a process killed or a machine stopped at any moment leaves the old file or the new one, and two
// writers to one target each rename a whole file of their own. On failure the temporary is removed and the message
// names the file: "anim.glb: cannot write the file (Permission denied)". A link is followed (the file it names is
// replaced, the link stays); a device or a pipe (/dev/stdout) is written in place.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

// The mkstemp pattern of the temporaries WriteFileAtomically makes for `path`: "dir/.name.XXXXXX". A killed writer
// leaves its temporary; tests and cleanup find them by it.
std::string TemporaryPattern(const std::string& path);

}  // namespace keysketch::io
