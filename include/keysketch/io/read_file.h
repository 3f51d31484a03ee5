// Reading a whole file of outside input into memory, with a bound: every reader of files (JSON, BVH, page images)
// goes through it, so no file can make one use unbounded memory or wait forever.
#pragma once

#include <cstdint>
#include <string>

#include "keysketch/core/result.h"

namespace keysketch::io {

// The bytes of the regular file `path`, at most `max_bytes` of them. A folder, a device (/dev/zero), a FIFO or a
// socket is refused before it is opened ("x: is a device, not a file"), so nothing blocks or grows without end; a
// file larger than `max_bytes` is refused from its size ("x: the file is N bytes; at most M are read"), and one that
// grows past the bound while it is read is refused too: the bound holds for what is read, not only for the size
// reported up front. Every message is one line naming the file.
Result<std::string> ReadFileBounded(const std::string& path, std::int64_t max_bytes);

}  // namespace keysketch::io
