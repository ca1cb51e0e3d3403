#include "eval/geodetic.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hvio::eval {
namespace {

// GeographicLib's CartConvert reproduces Forward() exactly: only printing rounds (to 1e-9 m).
constexpr double kPrintTolM = 2e-9;

TEST(LocalEnu, MatchesCartConvert) {
  const LocalEnu local(47.3977, 8.5456, 410.0);
  // echo "47.3987 8.5476 430.5" | CartConvert -l 47.3977 8.5456 410 -p 9
  //   -> 150.986921198 111.188058567 20.497245923
  const Vec3 a = local.toEnu(47.3987, 8.5476, 430.5);
  EXPECT_NEAR(a.x(), 150.986921198, kPrintTolM);
  EXPECT_NEAR(a.y(), 111.188058567, kPrintTolM);
  EXPECT_NEAR(a.z(), 20.497245923, kPrintTolM);
  // echo "47.3967 8.5436 405.25" | CartConvert -l 47.3977 8.5456 410 -p 9
  //   -> -150.992038130 -111.183718908 -4.752754134
  const Vec3 b = local.toEnu(47.3967, 8.5436, 405.25);
  EXPECT_NEAR(b.x(), -150.992038130, kPrintTolM);
  EXPECT_NEAR(b.y(), -111.183718908, kPrintTolM);
  EXPECT_NEAR(b.z(), -4.752754134, kPrintTolM);
  // echo "47.3977 8.5456 410.0" | CartConvert -l 47.3977 8.5456 410 -p 9 -> 0 0 0
  EXPECT_LT(local.toEnu(47.3977, 8.5456, 410.0).norm(), kPrintTolM);
}

TEST(LocalEnu, MatchesCartConvertSouthernEasternHemisphere) {
  // echo "-33.8568 151.2153 25" | CartConvert -l -33.8570 151.2150 20 -p 9
  //   -> 27.761965229 22.184007562 4.999900926
  const Vec3 p = LocalEnu(-33.8570, 151.2150, 20.0).toEnu(-33.8568, 151.2153, 25.0);
  EXPECT_NEAR(p.x(), 27.761965229, kPrintTolM);
  EXPECT_NEAR(p.y(), 22.184007562, kPrintTolM);
  EXPECT_NEAR(p.z(), 4.999900926, kPrintTolM);
}

TEST(Frames, NedFromEnuIsAProperRotationSwappingAxes) {
  const Mat3 C = nedFromEnu();
  EXPECT_NEAR(C.determinant(), 1.0, 1e-15);
  EXPECT_TRUE((C * C.transpose()).isIdentity(1e-15));
  EXPECT_TRUE((C * Vec3(1, 2, 3)).isApprox(Vec3(2, 1, -3)));  // east 1, north 2, up 3
  EXPECT_TRUE(frameFromEnu(EvalFrame::kEnu).isIdentity());
}

RtkSample fix(int64_t t_ns, double lat, int quality) {
  RtkSample s;
  s.t_ns = t_ns;
  s.latitude_deg = lat;
  s.longitude_deg = 8.5456;
  s.altitude_m = 410.0;
  s.fix = quality;
  return s;
}

TEST(RtkTrack, OriginIsTheFirstFixedRowAndOthersAreSkippedAndCounted) {
  const std::vector<RtkSample> samples = {fix(1, 47.0, 5), fix(2, 47.001, 4), fix(3, 47.002, 1),
                                          fix(4, 47.003, 4)};
  const RtkTrack track = rtkTrack(samples, "rtk.csv");
  EXPECT_EQ(track.rows_total, 4u);
  EXPECT_EQ(track.rows_not_fixed, 2u);
  ASSERT_EQ(track.t_ns, (std::vector<int64_t>{2, 4}));
  EXPECT_DOUBLE_EQ(track.origin_latitude_deg, 47.001);
  EXPECT_LT(track.p_enu_antenna[0].norm(), 1e-9);
  // 0.002 deg of latitude is about 222 m north.
  EXPECT_NEAR(track.p_enu_antenna[1].y(), 222.4, 0.5);
}

TEST(RtkTrack, NoFixedRowIsAnInputError) {
  try {
    rtkTrack({fix(1, 47.0, 5), fix(2, 47.0, 1)}, "rtk.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "rtk.csv");
    EXPECT_EQ(e.field(), "column 5 (fix)");
  }
}

}  // namespace
}  // namespace hvio::eval
