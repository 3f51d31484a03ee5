// printf-style formatting into a std::string, for the command's tables.
#pragma once

#include <cstdio>
#include <string>

namespace keysketch::cli {

// At most 255 characters: enough for one table row.
template <class... Args>
std::string Format(const char* format, Args... args) {
  char text[256];
  std::snprintf(text, sizeof text, format, args...);
  return text;
}

}  // namespace keysketch::cli
