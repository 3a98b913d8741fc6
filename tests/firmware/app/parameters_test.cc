#include "cdra/app/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdra/core/cable_kinematics.h"
#include "cdra/generated/prototype_arm.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::FactoryParameters;

// Node ids 1, 2, 3 get the shoulder, elbow and wrist of the default arm.
TEST(Parameters, TheFactoryGeometryFollowsTheNodeId) {
  const auto arm = generated::PrototypeArm<float>();
  const Role roles[] = {Role::kShoulder, Role::kElbow, Role::kWrist};
  for (uint8_t id = 1; id <= 3; ++id) {
    ModuleParams m{};
    GeometryParams g{};
    ASSERT_TRUE(DefaultModule(id, &m, &g));
    const core::ModuleGeometry<float>& want = arm.module[id - 1];
    EXPECT_EQ(m.role, roles[id - 1]);
    EXPECT_EQ(m.cables, want.cables());
    EXPECT_EQ(m.joint, id == 2 ? JointType::kRevolute : JointType::kSpherical);
    const core::CableVector<float> home =
        core::CableLengths(want, core::Mat3<float>::Identity().eval());
    for (int i = 0; i < want.cables(); ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(g.base_mm[i][k], want.base(k, i));
        EXPECT_EQ(g.platform_mm[i][k], want.platform(k, i));
      }
      EXPECT_FLOAT_EQ(g.home_length_mm[i], home(i));
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(g.lower_rad[k], want.limits.lower(k));
      EXPECT_EQ(g.upper_rad[k], want.limits.upper(k));
    }
    const Parameters p = FactoryParameters(id);
    EXPECT_EQ(Validate(p), ParamError::kOk) << ToString(Validate(p));
    const core::ModuleGeometry<float> back = ModuleGeometryOf(p);
    EXPECT_TRUE(back.base.isApprox(want.base));
    EXPECT_TRUE(back.platform.isApprox(want.platform));
    EXPECT_EQ(back.type, want.type);
  }
  // The elbow's home lengths: |b - p| at alpha = 0 from Fig. 3.9's points.
  const Parameters elbow = FactoryParameters(2);
  EXPECT_NEAR(elbow.geometry.home_length_mm[0], std::hypot(3.5, 23.0), 1e-4);
  EXPECT_NEAR(elbow.geometry.home_length_mm[1], std::hypot(9.5, 162.0), 1e-3);
  ModuleParams m{};
  GeometryParams g{};
  EXPECT_FALSE(DefaultModule(0, &m, &g));
  EXPECT_FALSE(DefaultModule(4, &m, &g));
  EXPECT_FALSE(DefaultModule(127, &m, &g));
}

TEST(Parameters, AnUnconfiguredModuleIsRefused) {
  Parameters p = FactoryParameters(7);  // no factory geometry for node 7
  EXPECT_EQ(p.module.joint, JointType::kUnconfigured);
  EXPECT_EQ(Validate(p), ParamError::kModule);
}

// Each group's checks refuse what the loops could not run on.
TEST(Parameters, ValidateNamesTheFirstBadGroup) {
  const Parameters good = FactoryParameters(testing::kShoulder);
  struct Case {
    const char* what;
    void (*spoil)(Parameters*);
    ParamError want;
  };
  const Case cases[] = {
      {"joint 2", [](Parameters* p) { p->module.joint = JointType{2}; },
       ParamError::kModule},
      {"3 cables for 3 DOF", [](Parameters* p) { p->module.cables = 3; },
       ParamError::kModule},
      {"7 cables", [](Parameters* p) { p->module.cables = 7; },
       ParamError::kModule},
      {"NaN point",
       [](Parameters* p) { p->geometry.base_mm[2][1] = std::nanf(""); },
       ParamError::kGeometry},
      {"zero-length cable",
       [](Parameters* p) {
         for (int k = 0; k < 3; ++k) {
           p->geometry.platform_mm[4][k] = p->geometry.base_mm[4][k];
         }
       },
       ParamError::kGeometry},
      {"home length 0",
       [](Parameters* p) { p->geometry.home_length_mm[5] = 0; },
       ParamError::kGeometry},
      {"empty range",
       [](Parameters* p) {
         p->geometry.lower_rad[1] = 1.0f;
         p->geometry.upper_rad[1] = 0.5f;
       },
       ParamError::kGeometry},
      {"0 counts", [](Parameters* p) { p->actuation.counts_per_rev = 0; },
       ParamError::kActuation},
      {"no drum", [](Parameters* p) { p->actuation.drum_radius_mm = 0; },
       ParamError::kActuation},
      {"negative k'",
       [](Parameters* p) { p->actuation.cable_stiffness_n = -1.0f; },
       ParamError::kActuation},
      {"NaN k'", [](Parameters* p) { p->actuation.cable_stiffness_n = NAN; },
       ParamError::kActuation},
      {"zero gain", [](Parameters* p) { p->sensors.gain_n_per_v[0] = 0; },
       ParamError::kSensors},
      {"negative kp", [](Parameters* p) { p->loop.position_kp = -1; },
       ParamError::kLoop},
      {"min >= max",
       [](Parameters* p) { p->limits.min_tension_n = p->limits.max_tension_n; },
       ParamError::kLimits},
      {"no residual limit", [](Parameters* p) { p->limits.fk_residual_mm = 0; },
       ParamError::kLimits},
      {"level below T_min",
       [](Parameters* p) {
         p->distribution.lower_level_n = p->limits.min_tension_n - 1.0f;
       },
       ParamError::kDistribution},
      {"negative stiffness target",
       [](Parameters* p) { p->distribution.stiffness_target = -1.0f; },
       ParamError::kDistribution},
      {"NaN stiffness target",
       [](Parameters* p) { p->distribution.stiffness_target = NAN; },
       ParamError::kDistribution},
      {"overrun never drains",
       [](Parameters* p) { p->timing.overrun_drain_steps = 0; },
       ParamError::kTiming},
      {"negative tension cut-off",
       [](Parameters* p) { p->filters.tension_cutoff_hz = -1.0f; },
       ParamError::kFilters},
      {"infinite rate cut-off",
       [](Parameters* p) {
         p->filters.rate_cutoff_hz = std::numeric_limits<float>::infinity();
       },
       ParamError::kFilters},
      {"low-tension fraction 1",
       [](Parameters* p) { p->faults.low_tension_fraction = 1.0f; },
       ParamError::kFaultThresholds},
      {"negative joint margin",
       [](Parameters* p) { p->faults.joint_margin_rad = -0.01f; },
       ParamError::kFaultThresholds},
      {"taut below the low-tension fault",
       [](Parameters* p) {
         p->take_up.taut_fraction = p->faults.low_tension_fraction;
       },
       ParamError::kTakeUp},
      {"hold longer than the timeout",
       [](Parameters* p) { p->take_up.hold_s = p->take_up.timeout_s; },
       ParamError::kTakeUp},
      {"negative slew limit",
       [](Parameters* p) { p->output.tension_slew_n_per_s = -1.0f; },
       ParamError::kOutput},
      {"negative drive inertia",
       [](Parameters* p) { p->feedforward.drive_inertia_kg_m2 = -1e-6f; },
       ParamError::kFeedForward},
      {"drive inertia not finite",
       [](Parameters* p) {
         p->feedforward.drive_inertia_kg_m2 = std::nanf("");
       },
       ParamError::kFeedForward},
  };
  for (const Case& c : cases) {
    Parameters p = good;
    c.spoil(&p);
    EXPECT_EQ(Validate(p), c.want) << c.what;
  }
  // Cables beyond the count are not looked at.
  Parameters elbow = FactoryParameters(testing::kElbow);
  elbow.geometry.base_mm[4][0] = std::nanf("");
  EXPECT_EQ(Validate(elbow), ParamError::kOk);
}

TEST(Parameters, TheCommandBoundIsTheLowerOfLimitAndRating) {
  Parameters p = FactoryParameters(testing::kShoulder);
  EXPECT_FLOAT_EQ(p.CommandMaxTension(), 200.0f);  // 0x2060 sub 2
  p.limits.max_tension_n = 300.0f;
  EXPECT_FLOAT_EQ(p.CommandMaxTension(), 250.0f);  // the unit's rating
}

}  // namespace
}  // namespace cdra::app
