#include "keysketch/core/check.h"

#include <gtest/gtest.h>

#include "keysketch/core/result.h"

namespace keysketch {
namespace {

// In the release build the tests run in (NDEBUG), a value asked of an error still stops the program, saying where.
TEST(CheckDeathTest, ValueOfAnErrorStopsInEveryBuild) {
  const Result<int> failed = Error{"no value"};
  EXPECT_DEATH((void)failed.value(), "internal error at .*result.h:[0-9]+: Result::value\\(\\) on an error");
}

TEST(CheckDeathTest, ABrokenInvariantNamesTheConditionAndPlace) {
  const int joints = 3;
  EXPECT_DEATH(KS_CHECK(joints == 4, "a figure with the wrong joints"),
               "check_test.cc:[0-9]+: a figure with the wrong joints \\(joints == 4 failed\\)");
}

TEST(Check, AHeldConditionDoesNothing) {
  int calls = 0;
  KS_CHECK(++calls == 1, "evaluated once");
  EXPECT_EQ(calls, 1);
  const Result<int> ok = 7;
  EXPECT_EQ(ok.value(), 7);
}

}  // namespace
}  // namespace keysketch
