// What the remaining cables of a module can do at home once one is lost
// (lost_cable.h): the controller's verdict at the measured pose, on the
// sim's plant (the verdict needs a pose, hence a plant to measure).
#include <gtest/gtest.h>

#include "cdra/core/arm_geometry.h"
#include "controlled_module.h"

namespace cdra::sim {
namespace {

app::RemainingCables WithoutCable(int module, int cable) {
  ControlledModule c(module, NodeDefaults(module));
  const core::JointVector<float> home =
      core::JointVector<float>::Zero(c.controller.parameters().dof());
  for (int ms = 0; ms < 500; ++ms) c.Step(home);
  c.controller.LoseCables(static_cast<core::CableMask>(1u << cable));
  return c.controller.Remaining();
}

// The shoulder's other five need a 6.7 : 1 spread: 24.5 N to 164 N, within
// T_max at the lower level.
TEST(RemainingCablesTest, TheShouldersFiveHoldIt) {
  EXPECT_EQ(WithoutCable(core::kShoulder, 0), app::RemainingCables::kHolding);
}

// The wrist's five are closed only at 27 : 1 (5 N to 135 N): at the
// lower level of 24.5 N the two taut ones would need 660 N.
TEST(RemainingCablesTest, TheWristsFiveAreClosedOnly) {
  EXPECT_EQ(WithoutCable(core::kWrist, 0), app::RemainingCables::kClosedOnly);
}

// One cable closes no 1-DOF module (n + 1 = 2 at least, §4.3.3).
TEST(RemainingCablesTest, TheElbowsOneIsOpen) {
  EXPECT_EQ(WithoutCable(core::kElbow, 0), app::RemainingCables::kOpen);
}

}  // namespace
}  // namespace cdra::sim
