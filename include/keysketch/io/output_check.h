// The check every command and the app's batch run make before writing a file: nothing read is written over.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/result.h"

namespace keysketch::io {

// Refuses an output that is one of `inputs` (the same file, also through a link or another name: "a.json: is also
// an input; writing it would replace what is read"), and a read-only output (no write permission bit, as root too)
// unless `force`, a folder, and an output in a folder that does not exist. Standard output ("-"), an output that
// does not exist yet and a device or pipe pass; so does an empty name (no output).
Status CheckOutput(const std::string& output, const std::vector<std::string>& inputs, bool force);

// Refuses an output whose name does not end in `extension` (".json", any case) with "OUTPUT: " + `refusal`: the
// file would not be what its name says, and one named for a page image would replace it. An empty name, "-"
// (stdout) and an existing device or pipe (/dev/stdout, >(jq .)) pass: they are written in place, whatever their
// name.
Status CheckOutputName(const std::string& output, const std::string& extension, const std::string& refusal);

// Whether two names are one file: the same path once made absolute and normal, or one existing file through a link
// or another name. Two outputs of one run must not be.
bool SameFile(const std::string& a, const std::string& b);

}  // namespace keysketch::io
