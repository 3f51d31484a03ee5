#include "keysketch/core/check.h"

#include <cstdio>
#include <cstdlib>

namespace keysketch::internal {

void CheckFailed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "keysketch: internal error at %s:%d: %s (%s failed); please report it\n", file, line, message,
               condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace keysketch::internal
