#include "cdra/app/od_binding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_parameters.h"

namespace cdra::app {
namespace {

// The EDS's process-value scaling (protocol/vectors/pdo.jsonl examples).
TEST(OdBinding, ScaledIntegersSaturate) {
  EXPECT_EQ(ToUint16(167.25f, kLengthUnitMm), 16725);
  EXPECT_EQ(ToUint16(655.35f, kLengthUnitMm), 65535);
  EXPECT_EQ(ToUint16(700.0f, kLengthUnitMm), 65535);
  EXPECT_EQ(ToUint16(-1.0f, kLengthUnitMm), 0);
  EXPECT_EQ(ToUint16(std::numeric_limits<float>::infinity(), kLengthUnitMm),
            65535);
  EXPECT_EQ(ToUint16(std::nanf(""), kLengthUnitMm), 65535);
  EXPECT_EQ(ToInt16(20.5f, kTensionUnitN), 2050);
  EXPECT_EQ(ToInt16(-1.5f, kTensionUnitN), -150);
  EXPECT_EQ(ToInt16(-400.0f, kTensionUnitN), -32768);
  EXPECT_EQ(ToInt16(400.0f, kTensionUnitN), 32767);
  EXPECT_EQ(ToInt16(-3.1416f, kAngleUnitRad), -31416);
  EXPECT_EQ(ToInt16(std::nanf(""), kAngleUnitRad), 0);
}

TEST(OdBinding, ParametersReadBackWhatWasWritten) {
  od::Storage v = od::kDefaults;
  ModuleParams m{};
  GeometryParams g{};
  ASSERT_TRUE(DefaultModule(3, &m, &g));
  WriteModule(m, g, &v);
  v.loop_gains.position_ki = 2.5f;
  v.limits.fk_residual_limit = 1.5f;
  v.tension_sensor_offset[4] = 0.125f;
  const Parameters p = ReadParameters(v);
  EXPECT_EQ(p.module.joint, JointType::kSpherical);
  EXPECT_EQ(p.module.cables, 6);
  EXPECT_EQ(p.module.role, Role::kWrist);
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(p.geometry.base_mm[i][k], g.base_mm[i][k]);
      EXPECT_EQ(p.geometry.platform_mm[i][k], g.platform_mm[i][k]);
    }
    EXPECT_EQ(p.geometry.home_length_mm[i], g.home_length_mm[i]);
  }
  EXPECT_EQ(p.loop.position_ki, 2.5f);
  EXPECT_EQ(p.limits.fk_residual_mm, 1.5f);
  EXPECT_EQ(p.sensors.offset_v[4], 0.125f);
  EXPECT_EQ(p.actuation.counts_per_rev, 4000u);
  EXPECT_EQ(Validate(p), ParamError::kOk);
}

// 0x2080-0x2083, each sub to its own field (distinct values, so a swap
// shows), the defaults being the constants they replaced.
TEST(OdBinding, TheTunablesReadBackWhatWasWritten) {
  od::Storage v = od::kDefaults;
  const Parameters d = ReadParameters(v);
  EXPECT_EQ(d.timing.overrun_limit, 10u);
  EXPECT_EQ(d.filters.tension_cutoff_hz, 0.0f);
  EXPECT_EQ(d.filters.rate_cutoff_hz, 100.0f);
  EXPECT_EQ(d.faults.low_tension_fraction, 0.5f);
  EXPECT_EQ(d.take_up.timeout_s, 2.0f);
  v.control_timing = {2, 7, 9};
  v.signal_filters = {3, 11.0f, 12.0f};
  v.fault_thresholds = {5, 0.25f, 0.2f, 0.03f, 0.04f, 0.6f};
  v.take_up = {4, 0.7f, 8.0f, 0.02f, 3.0f};
  const Parameters p = ReadParameters(v);
  EXPECT_EQ(p.timing.overrun_limit, 7u);
  EXPECT_EQ(p.timing.overrun_drain_steps, 9u);
  EXPECT_EQ(p.filters.tension_cutoff_hz, 11.0f);
  EXPECT_EQ(p.filters.rate_cutoff_hz, 12.0f);
  EXPECT_EQ(p.faults.low_tension_fraction, 0.25f);
  EXPECT_EQ(p.faults.high_tension_margin, 0.2f);
  EXPECT_EQ(p.faults.tension_persist_s, 0.03f);
  EXPECT_EQ(p.faults.joint_margin_rad, 0.04f);
  EXPECT_EQ(p.faults.residual_settle_s, 0.6f);
  EXPECT_EQ(p.take_up.taut_fraction, 0.7f);
  EXPECT_EQ(p.take_up.rest_mm_s, 8.0f);
  EXPECT_EQ(p.take_up.hold_s, 0.02f);
  EXPECT_EQ(p.take_up.timeout_s, 3.0f);
  v.position_loop_output.tension_slew_limit = 500.0f;
  EXPECT_EQ(ReadParameters(v).output.tension_slew_n_per_s, 500.0f);
  EXPECT_EQ(d.output.tension_slew_n_per_s, 0.0f);       // no limit by default
  EXPECT_EQ(d.feedforward.drive_inertia_kg_m2, 1e-5f);  // the sim's rotor
  v.feed_forward.drive_inertia = 2e-5f;
  EXPECT_EQ(ReadParameters(v).feedforward.drive_inertia_kg_m2, 2e-5f);
}

TEST(OdBinding, SetpointsComeOutInSiUnits) {
  od::Storage v = od::kDefaults;
  v.joint_angle_setpoint[0] = 5236;
  v.joint_angle_setpoint[1] = 10000;
  v.joint_angle_setpoint[2] = -2500;
  v.cable_length_setpoint[1] = 16725;
  v.cable_tension_setpoint[5] = -150;
  const core::JointVector<float> q = JointSetpoint(v, 3);
  EXPECT_FLOAT_EQ(q(0), 0.5236f);
  EXPECT_FLOAT_EQ(q(1), 1.0f);
  EXPECT_FLOAT_EQ(q(2), -0.25f);
  EXPECT_EQ(JointSetpoint(v, 1).size(), 1);
  EXPECT_FLOAT_EQ(LengthSetpoint(v, 6)(1), 167.25f);
  EXPECT_FLOAT_EQ(TensionSetpoint(v, 6)(5), -1.5f);
}

TEST(OdBinding, OnlyTheConfigurationObjectsAreConfiguration) {
  EXPECT_TRUE(IsConfigurationIndex(0x2000));
  EXPECT_TRUE(IsConfigurationIndex(0x2016));
  EXPECT_TRUE(IsConfigurationIndex(0x2060));
  EXPECT_TRUE(IsConfigurationIndex(0x2090));  // the home (homing.h)
  EXPECT_TRUE(IsConfigurationIndex(0x2091));
  EXPECT_TRUE(IsConfigurationIndex(0x2093));
  EXPECT_FALSE(IsConfigurationIndex(0x2092));  // the homing's result
  EXPECT_TRUE(IsConfigurationIndex(0x2080));   // the tunables
  EXPECT_TRUE(IsConfigurationIndex(0x2084));
  EXPECT_TRUE(IsConfigurationIndex(0x2086));   // feed-forward
  EXPECT_FALSE(IsConfigurationIndex(0x2100));  // setpoints
  EXPECT_FALSE(IsConfigurationIndex(0x2200));  // telemetry
  EXPECT_FALSE(IsConfigurationIndex(0x6040));
  EXPECT_FALSE(IsConfigurationIndex(0x1017));
}

}  // namespace
}  // namespace cdra::app
