// Text from a file, shown in a one-line message: control bytes escaped so the message stays one line and does not
// drive the terminal, and cut short so a 10^6-digit number or a binary blob cannot make a megabyte "line".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "keysketch/core/limits.h"

namespace keysketch::io {

// `text` with "\n", "\r", "\t" and other control bytes (below 0x20, and 0x7f) written as escapes ("\n", "\x1b"), cut
// after `max_chars` characters (UTF-8 sequences are not split) with "…" after the cut.
std::string ForMessage(std::string_view text, size_t max_chars = kMaxQuotedChars);
// ForMessage in single quotes: "'1e99999…'".
std::string QuoteForMessage(std::string_view text, size_t max_chars = kMaxQuotedChars);

}  // namespace keysketch::io
