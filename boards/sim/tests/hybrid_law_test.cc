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

#include "controlled_module.h"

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
  app::SetpointGenerator::Limits limits;
  limits.max_joint_rate_rad_s = 50.0f;  // the cable speed limit binds
  ControlledModule m(move.module_index, p, limits);
  double worst = 0.0;  // the largest joint error after the move's end
  for (int k = 0; k < 4000; ++k) {
    m.Step(target);
    if (k < 2000) continue;
    const core::JointVector<double> q = m.plant.joints();
    for (int i = 0; i < q.size(); ++i) {
      worst = std::max(worst, std::fabs(q(i) - target(i)));
    }
  }
  ASSERT_TRUE(m.sent() && m.accepted());
  EXPECT_EQ(core::CountCables(m.controller.position_cables()), p.dof());
  EXPECT_LT(worst, 0.5 * kPi / 180) << "the platform did not settle there";
}

INSTANTIATE_TEST_SUITE_P(PrototypeModules, HybridFastMove,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Bool()));

}  // namespace
}  // namespace cdra::sim
