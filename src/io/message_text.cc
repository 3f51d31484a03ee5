#include "keysketch/io/message_text.h"

namespace keysketch::io {

std::string ForMessage(std::string_view text, size_t max_chars) {
  std::string out;
  size_t chars = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const auto u = static_cast<unsigned char>(text[i]);
    const bool continuation = (u & 0xC0) == 0x80;  // inside a UTF-8 sequence: not a character of its own
    if (!continuation && chars++ == max_chars) return out + "…";
    if (u >= 0x20 && u != 0x7f) {
      out += text[i];
    } else if (u == '\n') {
      out += "\\n";
    } else if (u == '\r') {
      out += "\\r";
    } else if (u == '\t') {
      out += "\\t";
    } else {
      static const char* hex = "0123456789abcdef";
      out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    }
  }
  return out;
}

std::string QuoteForMessage(std::string_view text, size_t max_chars) { return "'" + ForMessage(text, max_chars) + "'"; }

}  // namespace keysketch::io
