// KS_CHECK: a programmer's error caught in every build. `assert` vanishes with NDEBUG (the release builds users
// run), turning a broken invariant into undefined behaviour; KS_CHECK stops the program at once, saying where
// and why, so the fault is found and never silently writes a wrong result.
#pragma once

namespace keysketch::internal {
[[noreturn]] void CheckFailed(const char* condition, const char* message, const char* file, int line);
}  // namespace keysketch::internal

// KS_CHECK(index < size, "joint index past the figure") — `message` is a string literal saying what broke.
#define KS_CHECK(condition, message) \
  ((condition) ? static_cast<void>(0) : ::keysketch::internal::CheckFailed(#condition, message, __FILE__, __LINE__))
