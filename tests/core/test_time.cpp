#include <gtest/gtest.h>

#include "core/time.h"

namespace hvio {
namespace {

TEST(Time, ParsesDecimalSecondsExactly) {
  EXPECT_EQ(parseSecondsToNs("1403636579.763555584"), 1'403'636'579'763'555'584);
  EXPECT_EQ(parseSecondsToNs("1600000007.95"), 1'600'000'007'950'000'000);
  EXPECT_EQ(parseSecondsToNs("12"), 12'000'000'000);
  EXPECT_EQ(parseSecondsToNs("-0.5"), -500'000'000);
  EXPECT_EQ(parseSecondsToNs("0.0000000015"), 2);  // the 10th decimal rounds
  EXPECT_EQ(parseSecondsToNs("1.5e3"), 1'500'000'000'000);
}

TEST(Time, RejectsWhatIsNotANumber) {
  for (const char* bad :
       {"", ".", "1.2.3", "abc", "1x", "nan", "1e999", "12345678901.0", "9999999999.0"}) {
    EXPECT_FALSE(parseSecondsToNs(bad).has_value()) << bad;
  }
}

TEST(Time, LargestRepresentableTime) {
  EXPECT_EQ(parseSecondsToNs("9223372035.5"), 9'223'372'035'500'000'000);
}

TEST(Time, SecondsAndNanoseconds) {
  EXPECT_EQ(secondsToNs(1.25), 1'250'000'000);
  EXPECT_DOUBLE_EQ(nsToSeconds(2'500'000'000), 2.5);
}

}  // namespace
}  // namespace hvio
