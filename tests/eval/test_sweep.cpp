#include "eval/sweep.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hvio::eval {
namespace {

TEST(Sweep, ParsesAKeyAndItsValues) {
  const Sweep s = parseSweep("estimator.init.start_height_m=0.5,1.0,2");
  EXPECT_EQ(s.key, "estimator.init.start_height_m");
  EXPECT_EQ(s.values, (std::vector<std::string>{"0.5", "1.0", "2"}));
  EXPECT_EQ(parseSweep("a.b=x").values, std::vector<std::string>{"x"});
}

TEST(Sweep, BadSweepsAreInputErrorsNamingSweep) {
  for (const char* text : {"", "novalue", "=1,2", "a.b=", "a.b=1,,2", "a.b=1,", "a.b=1,2,1"}) {
    try {
      parseSweep(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--sweep") << text;
    }
  }
}

TEST(Sweep, PointsAreTheProductTheLastSweepFastest) {
  const auto points = sweepPoints({parseSweep("a=1,2"), parseSweep("b.c=x,y,z")});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].name, "a=1,b.c=x");
  EXPECT_EQ(points[1].name, "a=1,b.c=y");
  EXPECT_EQ(points[5].name, "a=2,b.c=z");
  EXPECT_EQ(points[5].overrides, (std::vector<std::string>{"a=2", "b.c=z"}));
  const auto none = sweepPoints({});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].name, "");
  EXPECT_TRUE(none[0].overrides.empty());
  EXPECT_THROW(sweepPoints({parseSweep("a=1"), parseSweep("a=2")}), InputError);
}

}  // namespace
}  // namespace hvio::eval
