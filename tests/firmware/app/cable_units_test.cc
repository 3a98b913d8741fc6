// Unit conversions against the numbers of the cable actuation unit (§5.2.1:
// 4000 counts/rev, 4:1 belt, 250 N, 0.3 m/s) with the EDS's assumed 10 mm
// drum.
#include "cdra/app/cable_units.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::FactoryParameters;

TEST(CableUnits, TheDefaultsAreTheThesisActuationUnit) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  EXPECT_EQ(p.actuation.counts_per_rev, 4000u);
  EXPECT_FLOAT_EQ(p.actuation.belt_ratio, 4.0f);
  EXPECT_FLOAT_EQ(p.actuation.drum_radius_mm, 10.0f);
  EXPECT_FLOAT_EQ(p.actuation.max_speed_mm_s, 300.0f);
  EXPECT_FLOAT_EQ(p.actuation.max_tension_n, 250.0f);
}

TEST(CableUnits, OneCountIsTheDrumCircumferenceOverSixteenThousand) {
  const CableUnits u(FactoryParameters(testing::kShoulder));
  // 2 pi 10 mm per drum turn, 4 motor turns of 4000 counts each.
  EXPECT_NEAR(u.mm_per_count(), 2.0 * M_PI * 10.0 / 16000.0, 1e-9);
  EXPECT_NEAR(u.mm_per_count(), 0.0039270, 1e-7);
  // 0.3 m/s is 76394 counts/s at the encoder: 19.1 motor rev/s = 1146 rpm.
  const double counts_per_s = 300.0 / u.mm_per_count();
  EXPECT_NEAR(counts_per_s, 76394.0, 1.0);
  EXPECT_NEAR(counts_per_s / 4000.0 * 60.0, 1145.9, 0.1);
}

TEST(CableUnits, TheMaximumTensionNeedsFiveEighthsOfANewtonMetre) {
  const CableUnits u(FactoryParameters(testing::kShoulder));
  // 250 N on a 10 mm drum is 2.5 N m, through 4:1 at the motor 0.625 N m.
  EXPECT_NEAR(u.MotorTorque(250.0f), 0.625f, 1e-6f);
  EXPECT_NEAR(u.Tension(0.625f), 250.0f, 1e-4f);
  EXPECT_FLOAT_EQ(u.MotorTorque(0.0f), 0.0f);
}

TEST(CableUnits, CountsAndLengthsRoundTrip) {
  const CableUnits u(FactoryParameters(testing::kElbow));
  const float home = 123.4f;
  EXPECT_FLOAT_EQ(u.LengthMm(500, 500, home), home);
  // Winding in (counts up) shortens the cable.
  EXPECT_LT(u.LengthMm(600, 500, home), home);
  EXPECT_NEAR(u.LengthMm(500 + 16000, 500, home), home - 2 * M_PI * 10, 1e-3);
  for (int32_t c : {-2000000, -77, 0, 1, 76394, 2000000}) {
    const float l = u.LengthMm(c, 0, home);
    EXPECT_EQ(u.Counts(l, 0, home), c) << c;
  }
  // Large absolute counts do not cost resolution: only the difference to
  // home matters.
  const int32_t big = 2000000000;
  EXPECT_NEAR(u.LengthMm(big + 1, big, home), home - u.mm_per_count(), 1e-5);
}

TEST(CableUnits, ACableUnderTensionIsLongerByTOverKPrimeOfItsFreeLength) {
  Parameters p = FactoryParameters(testing::kElbow);
  // k' = 5e4 N (0x2030 sub 6): at the 250 N rating, 0.5 % (§5.2.1a, 4.11).
  EXPECT_FLOAT_EQ(p.actuation.cable_stiffness_n, 5.0e4f);
  const CableUnits u(p);
  EXPECT_NEAR(u.StretchedMm(150.0f, 250.0f), 150.75f, 1e-4f);
  EXPECT_FLOAT_EQ(u.StretchedMm(150.0f, 0.0f), 150.0f);
  // A negative reading (noise on a slack cable) does not shorten it.
  EXPECT_FLOAT_EQ(u.StretchedMm(150.0f, -3.0f), 150.0f);
  for (float t : {0.0f, 5.0f, 80.0f, 250.0f}) {
    EXPECT_NEAR(u.FreeMm(u.StretchedMm(123.4f, t), t), 123.4f, 1e-4f) << t;
  }
  p.actuation.cable_stiffness_n = 0.0f;  // rigid
  const CableUnits rigid(p);
  EXPECT_FLOAT_EQ(rigid.StretchedMm(150.0f, 250.0f), 150.0f);
  EXPECT_FLOAT_EQ(rigid.FreeMm(150.0f, 250.0f), 150.0f);
}

TEST(CableUnits, TensionSensorsAreCalibratedByGainAndOffset) {
  Parameters p = FactoryParameters(testing::kElbow);
  EXPECT_FLOAT_EQ(p.sensors.gain_n_per_v[0], 25.0f);  // EDS default, N/V
  p.sensors.gain_n_per_v[1] = 50.0f;
  p.sensors.offset_v[1] = 0.2f;
  const CableUnits u(p);
  EXPECT_FLOAT_EQ(u.SensorTension(0, 4.0f), 100.0f);
  EXPECT_FLOAT_EQ(u.SensorTension(1, 0.2f), 0.0f);
  EXPECT_FLOAT_EQ(u.SensorTension(1, 1.2f), 50.0f);
}

}  // namespace
}  // namespace cdra::app
