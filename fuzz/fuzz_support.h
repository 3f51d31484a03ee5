// What the fuzz targets share: the input as text, and the bundled `human` template for readers that need one.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "keysketch/core/limits.h"
#include "keysketch/core/skeleton.h"
#include "keysketch/io/template_file.h"

namespace keysketch::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A bundled template, loaded once; a fuzz run without it would test nothing, so it stops.
inline Skeleton Bundled(const char* name) {
  Result<Skeleton> s = io::LoadSkeleton(name, KEYSKETCH_TEMPLATE_DIR);
  if (!s) {
    std::fprintf(stderr, "fuzz: %s\n", s.error().c_str());
    std::abort();
  }
  return std::move(*s);
}
inline const Skeleton& Human() {
  static const Skeleton skeleton = Bundled("human");
  return skeleton;
}
inline const Skeleton& Stick() {
  static const Skeleton skeleton = Bundled("stick");
  return skeleton;
}

// A property that must hold for every input; failing it is a finding like a crash.
#define KEYSKETCH_FUZZ_CHECK(condition)                                                        \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "fuzz: %s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)

}  // namespace keysketch::fuzz
