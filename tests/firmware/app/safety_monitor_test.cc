#include "cdra/app/safety_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;
using testing::FactoryParameters;

constexpr float kDt = 1e-3f;

struct Inputs {
  explicit Inputs(int m)
      : tension(CableVector<float>::Constant(m, 30.0f)),
        following(CableVector<float>::Zero(m)),
        joints(core::JointVector<float>::Zero(m == 2 ? 1 : 3)) {
    in.drives_on = true;
    in.operation_enabled = true;
    in.position_control = true;
    in.tension = &tension;
    in.following = &following;
    in.pose_known = true;
    in.fk_residual = 0.1f;
    in.joints = &joints;
    if (m == 2)
      joints(0) = 0.5f;
    else
      joints << 0.0f, 0.5f, 0.0f;
  }
  SafetyInputs in;
  CableVector<float> tension;
  CableVector<float> following;
  core::JointVector<float> joints;
};

TEST(SafetyMonitor, NothingIsWrongInNormalOperation) {
  SafetyMonitor s(FactoryParameters(testing::kShoulder));
  Inputs x(6);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(s.Check(x.in, kDt), 0);
}

TEST(SafetyMonitor, TheHeartbeatIsImmediate) {
  SafetyMonitor s(FactoryParameters(testing::kShoulder));
  Inputs x(6);
  x.in.heartbeat_fault = true;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultHeartbeat);
}

// A lost cable is checked no more; a cable being wound in (lost_cable.h) is
// no following error and no FK residual; nor is anything of a module
// without closure, quick-stopped.
TEST(SafetyMonitor, LostWindingAndUnclosedCablesAreNotJudged) {
  SafetyMonitor s(FactoryParameters(testing::kShoulder));
  Inputs x(6);
  x.tension(0) = 0.0f;
  x.following(0) = -30.0f;
  x.in.lost = 1u << 0;
  for (int k = 0; k < 100; ++k) EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.lost = 0;
  x.in.winding = 1u << 0;
  x.in.fk_residual = 10.0f;
  EXPECT_EQ(s.Check(x.in, kDt), 0);  // the low tension not yet 50 ms
  x.in.winding = 0;
  x.in.closed = false;
  x.tension(0) = 24.5f;
  // Past the FK residual's settling time (0x2082 sub 5, 0.5 s).
  for (int k = 0; k < 600; ++k) EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.closed = true;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultFollowing | kFaultFkResidual);
}

// Above 1.1 T_max for 50 ms: one noisy sample is no fault, a held overload
// is, and the EMCY names the cable and its tension.
TEST(SafetyMonitor, ATensionHeldAboveTheMaximumFaults) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  SafetyMonitor s(p);
  Inputs x(6);
  const float high =
      (1.0f + p.faults.high_tension_margin) * p.limits.max_tension_n;
  x.tension(2) = high + 1.0f;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.tension(2) = 30.0f;  // back: the persistence restarts
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.tension(2) = high + 1.0f;
  const int needed =
      static_cast<int>(std::ceil(p.faults.tension_persist_s / kDt));
  for (int k = 1; k < needed; ++k) EXPECT_EQ(s.Check(x.in, kDt), 0) << k;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultTensionHigh);
  EXPECT_EQ(s.Detail(kFaultTensionHigh).item, 3);
  EXPECT_FLOAT_EQ(s.Detail(kFaultTensionHigh).value, high + 1.0f);
  // The commanded maximum itself is no fault.
  x.tension(2) = p.CommandMaxTension();
  for (int k = 0; k < 200; ++k) EXPECT_EQ(s.Check(x.in, kDt), 0);
  // Nor is it with the drives off... an overload is, at any time.
  x.in.drives_on = x.in.operation_enabled = false;
  x.tension(0) = high + 5.0f;
  FaultSet f = 0;
  for (int k = 0; k < 100; ++k) f |= s.Check(x.in, kDt);
  EXPECT_EQ(f, kFaultTensionHigh);
}

TEST(SafetyMonitor, ASlackCableFaultsOnlyWhileOperationIsEnabled) {
  const Parameters p = FactoryParameters(testing::kElbow);
  SafetyMonitor s(p);
  Inputs x(2);
  x.tension(1) = 0.0f;  // slack or broken
  FaultSet f = 0;
  for (int k = 0; k < 100; ++k) f |= s.Check(x.in, kDt);
  EXPECT_EQ(f, kFaultTensionLow);
  EXPECT_EQ(s.Detail(kFaultTensionLow).item, 2);
  // At the commanded minimum: fine.
  SafetyMonitor t(p);
  x.tension(1) = p.limits.min_tension_n;
  f = 0;
  for (int k = 0; k < 100; ++k) f |= t.Check(x.in, kDt);
  EXPECT_EQ(f, 0);
  // Slack with the drives off is normal.
  SafetyMonitor u(p);
  x.tension(1) = 0.0f;
  x.in.drives_on = x.in.operation_enabled = false;
  f = 0;
  for (int k = 0; k < 100; ++k) f |= u.Check(x.in, kDt);
  EXPECT_EQ(f, 0);
  // A dead sensor (NaN) is out of bounds.
  SafetyMonitor v(p);
  x.in.drives_on = x.in.operation_enabled = true;
  x.tension(0) = std::numeric_limits<float>::quiet_NaN();
  f = 0;
  for (int k = 0; k < 100; ++k) f |= v.Check(x.in, kDt);
  EXPECT_EQ(f, kFaultTensionLow | kFaultTensionHigh);
}

TEST(SafetyMonitor, FollowingErrorWhileDrivenUnderPositionControl) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  SafetyMonitor s(p);
  Inputs x(6);
  x.following(3) = -(p.limits.following_error_mm + 0.1f);
  EXPECT_EQ(s.Check(x.in, kDt), kFaultFollowing);
  EXPECT_EQ(s.Detail(kFaultFollowing).item, 4);
  EXPECT_FLOAT_EQ(s.Detail(kFaultFollowing).value,
                  -(p.limits.following_error_mm + 0.1f));
  x.in.position_control = false;  // mode -3: no length reference
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.position_control = true;
  x.in.drives_on = x.in.operation_enabled = false;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.following(3) = p.limits.following_error_mm;  // on the window: fine
  x.in.drives_on = x.in.operation_enabled = true;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
}

TEST(SafetyMonitor, TheFkResidualIsASensorConsistencyCheck) {
  const Parameters p = FactoryParameters(testing::kWrist);
  SafetyMonitor s(p);
  Inputs x(6);
  x.in.fk_residual = p.limits.fk_residual_mm + 0.5f;
  // Drives off: slack cables fit no rigid pose, and that is no sensor fault
  // (else a latched fault could never be reset).
  x.in.drives_on = x.in.operation_enabled = false;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.drives_on = x.in.operation_enabled = true;
  EXPECT_EQ(s.Check(x.in, kDt),
            0);  // just enabled: the slack is being taken up
  for (float t = 0.0f; t < p.faults.residual_settle_s; t += kDt)
    s.Check(x.in, kDt);
  EXPECT_EQ(s.Check(x.in, kDt), kFaultFkResidual);
  EXPECT_FLOAT_EQ(s.Detail(kFaultFkResidual).value,
                  p.limits.fk_residual_mm + 0.5f);
  x.in.fk_residual = std::numeric_limits<float>::infinity();  // no pose fits
  EXPECT_EQ(s.Check(x.in, kDt), kFaultFkResidual);
  x.in.pose_known = false;  // no FK yet
  EXPECT_EQ(s.Check(x.in, kDt), 0);
}

// While the slack is taken up (take_up.h) the checks that assume taut
// cables wait; only a take-up that does not end in time faults, naming the
// slackest cable.
TEST(SafetyMonitor, TheTakeUpSuspendsTheTautChecksUntilItsTimeout) {
  const Parameters p = FactoryParameters(testing::kWrist);
  SafetyMonitor s(p);
  Inputs x(6);
  x.in.taking_up = true;
  x.tension << 0.0f, 3.0f, 30.0f, 30.0f, 1.0f, 30.0f;  // three slack cables
  x.following(0) = 10.0f * p.limits.following_error_mm;
  x.in.fk_residual = 10.0f * p.limits.fk_residual_mm;
  x.joints(1) = p.geometry.upper_rad[1] + 1.0f;
  const int steps = static_cast<int>(std::lround(p.take_up.timeout_s / kDt));
  for (int k = 1; k < steps; ++k) ASSERT_EQ(s.Check(x.in, kDt), 0) << k;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultTensionLow);
  EXPECT_EQ(s.Detail(kFaultTensionLow).item, 1);
  EXPECT_EQ(s.Detail(kFaultTensionLow).value, 0.0f);
  // Taut again: the checks apply at once (the residual after its settle).
  SafetyMonitor t(p);
  x.in.taking_up = false;
  x.tension.setConstant(30.0f);
  EXPECT_EQ(t.Check(x.in, kDt), kFaultFollowing | kFaultJointLimit);
}

TEST(SafetyMonitor, JointLimitsWithAMarginWhileDriven) {
  const Parameters p = FactoryParameters(testing::kElbow);  // alpha in [0, 140]
  SafetyMonitor s(p);
  Inputs x(2);
  x.joints(0) = -0.5f * p.faults.joint_margin_rad;  // resting on the hard stop
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.joints(0) = -2.0f * p.faults.joint_margin_rad;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultJointLimit);
  EXPECT_EQ(s.Detail(kFaultJointLimit).item, 1);
  x.in.drives_on = x.in.operation_enabled = false;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.drives_on = true;
  x.joints(0) = p.geometry.upper_rad[0] + 2.0f * p.faults.joint_margin_rad;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultJointLimit);
}

// The overrun budget (0x2080, defaults 10 and 100): one step late by the
// limit is tolerated, one later than that faults at once, with the count.
TEST(SafetyMonitor, OneStepTooLateIsALoopOverrun) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  const uint32_t limit = p.timing.overrun_limit;
  ASSERT_GT(limit, 0u);
  SafetyMonitor s(p);
  Inputs x(6);
  x.in.missed_periods = limit;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.missed_periods = 0;
  for (uint32_t k = 0; k < limit * p.timing.overrun_drain_steps; ++k) {
    ASSERT_EQ(s.Check(x.in, kDt), 0);
  }
  x.in.missed_periods = limit + 1;
  EXPECT_EQ(s.Check(x.in, kDt), kFaultLoopOverrun);
  EXPECT_EQ(s.Detail(kFaultLoopOverrun).value, static_cast<float>(limit + 1));
  // An event: the next step on time has no fault (a reset clears it).
  x.in.missed_periods = 0;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
}

// Lateness that keeps coming faster than the bucket drains faults too,
// though no single step is late by the limit; slower than that it never
// does.
TEST(SafetyMonitor, RepeatedLatenessUsesUpTheBudget) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  const uint32_t drain = p.timing.overrun_drain_steps;
  ASSERT_GT(drain, 2u);
  Inputs x(6);
  SafetyMonitor slow(p);  // one missed period every drain steps
  for (int k = 0; k < 100000; ++k) {
    x.in.missed_periods = k % drain == 0 ? 1 : 0;
    ASSERT_EQ(slow.Check(x.in, kDt), 0) << k;
  }
  SafetyMonitor fast(p);  // one every drain / 2 steps
  int tripped = -1;
  for (int k = 0; k < 100000 && tripped < 0; ++k) {
    x.in.missed_periods = k % (drain / 2) == 0 ? 1 : 0;
    if (fast.Check(x.in, kDt) == kFaultLoopOverrun) tripped = k;
  }
  EXPECT_GT(tripped, 0);
  // 2 in, 1 out per drain steps: the limit's slack lasts limit drains.
  EXPECT_NEAR(tripped, static_cast<double>(p.timing.overrun_limit) * drain,
              drain);
}

// With the drives off nothing is driven: no fault, and nothing carried
// over into the next enable.
TEST(SafetyMonitor, NoOverrunFaultWithTheDrivesOff) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  SafetyMonitor s(p);
  Inputs x(6);
  x.in.drives_on = false;
  x.in.operation_enabled = false;
  x.in.missed_periods = 1000;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
  x.in.drives_on = true;
  x.in.operation_enabled = true;
  x.in.missed_periods = p.timing.overrun_limit;
  EXPECT_EQ(s.Check(x.in, kDt), 0);
}

}  // namespace
}  // namespace cdra::app
