// The hybrid position-force law (§5.3.1) of the firmware's module
// controller on the sim's plant (motor and drum inertia, elastic cables,
// the platform's dynamics): a far move as fast as the cable speed limit
// allows. The platform then lags its reference by tens of degrees and
// overshoots; the position cables, able to pay out only down to T_min, ask
// for more than they can exert, and without the force cables taking that
// share (cable_loop.h, ForceCableShares) the force cables' tensions ran the
// platform on until it tipped over into another pose.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "cdra/app/module_controller.h"
#include "cdra/generated/prototype_arm.h"
#include "module_plant.h"
#include "node_defaults.h"
#include "plant_hal.h"

namespace cdra::sim {
namespace {

constexpr double kPi = 3.141592653589793;

struct FastMove {
  int module_index;
  int dof;
  float target[3];
};

// (module index, soft): the EDS default gains (position Kp 20 N/mm, Kd 0.3
// N s/mm, tension Kp 0.3), with which the platform tipped over before the
// force cables took their share, or the softer ones that were the defaults
// before the hybrid law was (Kp 5, Kd 0.1, tension Kp 1).
class HybridFastMove : public ::testing::TestWithParam<std::tuple<int, bool>> {
};

TEST_P(HybridFastMove, ReachesAFarTargetWithoutTippingOver) {
  // The far targets of the loop tests (module_controller_test.cc).
  const FastMove moves[] = {
      {0, 3, {0.5f, 0.6f, 0.3f}},
      {1, 1, {0.8f, 0.0f, 0.0f}},
      {2, 3, {-1.0f, 0.5f, -0.4f}},
  };
  const FastMove& move = moves[std::get<0>(GetParam())];
  core::JointVector<float> target(move.dof);
  for (int i = 0; i < move.dof; ++i) target(i) = move.target[i];
  app::Parameters p = NodeDefaults(move.module_index);
  ASSERT_EQ(p.distribution.law, app::ControlLaw::kHybrid);
  if (std::get<1>(GetParam())) {
    p.loop.position_kp = 5.0f;
    p.loop.position_kd = 0.1f;
    p.loop.tension_kp = 1.0f;
  }
  PlantParams pp;
  pp.platform = DefaultPlatform(move.module_index);
  ModulePlant plant(generated::PrototypeArm<double>().module[move.module_index],
                    pp);
  PlantEncoders encoders(plant);
  PlantTensionSensors sensors(plant);
  PlantMotors motors(plant);
  app::ModuleController c;
  app::SetpointGenerator::Limits limits;
  limits.max_joint_rate_rad_s = 50.0f;  // the cable speed limit binds
  c.Configure(p, limits, encoders);
  c.Engage(app::Mode::kJointAngles);
  bool sent = false;
  double worst = 0.0;  // the largest joint error after the move's end
  const int steps_per_ms = static_cast<int>(1000 / plant.step_us());
  for (int k = 0; k < 4000; ++k) {
    for (int s = 0; s < steps_per_ms; ++s) plant.Step();
    c.Sense(encoders, sensors, 1e-3f);
    if (k % 10 == 0) c.EstimatePose();
    if (!sent && k >= 300 && !c.taking_up()) {
      int joint = -1;
      ASSERT_EQ(c.SetJointTarget(target, &joint),
                app::SetpointResult::kAccepted);
      sent = true;
    }
    c.Drive(1e-3f, motors);
    if (k < 2000) continue;
    const core::JointVector<double> q = plant.joints();
    for (int i = 0; i < q.size(); ++i) {
      worst = std::max(worst, std::fabs(q(i) - target(i)));
    }
  }
  ASSERT_TRUE(sent);
  EXPECT_EQ(core::CountCables(c.position_cables()), p.dof());
  EXPECT_LT(worst, 0.5 * kPi / 180) << "the platform did not settle there";
}

INSTANTIATE_TEST_SUITE_P(PrototypeModules, HybridFastMove,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Bool()));

}  // namespace
}  // namespace cdra::sim
