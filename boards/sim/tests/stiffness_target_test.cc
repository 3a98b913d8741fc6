// The stiffness target of the optimiser (0x2070 sub 3, stiff_tensions.h) in
// the controller on the sim's plant: the shoulder held off home reports its
// stiffness at the lower level (0x220A, 0x220B), and a target above it
// raises the level, and with it the tensions the plant's cables carry,
// until the module is that stiff; a target out of reach gives the stiffest
// feasible optimum and the hold goes on. The cables are the EDS default's
// (k' = 5e4 N, the sim's): tensions move K by under 0.5 % with them, so the
// targets here are within that.
#include <gtest/gtest.h>

#include <algorithm>

#include "controlled_module.h"

namespace cdra::sim {
namespace {

struct Held {
  float stiffness = 0.0f;  // N mm/rad
  float level = 0.0f;      // N
  float least_feedforward = 0.0f;
  double least_true_tension = 1e9;
  double worst_joint_error = 0.0;
};

Held HoldWithTarget(float target) {
  constexpr int kShoulder = 0;
  app::Parameters p = NodeDefaults(kShoulder);
  p.distribution.stiffness_target = target;
  ControlledModule m(kShoulder, p);
  core::JointVector<float> q(3);
  q << 0.1f, 0.3f, 0.0f;
  for (int k = 0; k < 2000; ++k) m.Step(q);
  EXPECT_TRUE(m.sent() && m.accepted());
  Held h;
  h.stiffness = m.controller.stiffness();
  h.level = m.controller.stiffness_level();
  h.least_feedforward = m.controller.feedforward().minCoeff();
  for (int i = 0; i < m.plant.cables(); ++i) {
    h.least_true_tension = std::min(h.least_true_tension, m.plant.tension(i));
  }
  for (int j = 0; j < 3; ++j) {
    h.worst_joint_error = std::max(
        h.worst_joint_error, std::abs(static_cast<double>(
                                 m.controller.measurement().joints(j) - q(j))));
  }
  return h;
}

TEST(StiffnessTarget, WithoutOneTheLevelIsTheLowerLevel) {
  const Held h = HoldWithTarget(0.0f);
  const float c0 = NodeDefaults(0).distribution.lower_level_n;
  EXPECT_GT(h.stiffness, 1e5f);  // N mm/rad: k' A L^-1 A^T, some 1e6
  EXPECT_EQ(h.level, c0);
  EXPECT_NEAR(h.least_feedforward, c0, 0.01f);
}

TEST(StiffnessTarget, ATargetAboveItRaisesTheTensions) {
  const Held plain = HoldWithTarget(0.0f);
  const float target = plain.stiffness * 1.0005f;
  const Held stiff = HoldWithTarget(target);
  std::printf(
      "shoulder at (0.1, 0.3, 0): %.0f N mm/rad at %.1f N; target %.0f: "
      "%.0f N mm/rad at %.1f N (true tensions from %.1f N to %.1f N)\n",
      plain.stiffness, plain.level, target, stiff.stiffness, stiff.level,
      plain.least_true_tension, stiff.least_true_tension);
  EXPECT_GE(stiff.stiffness, target);
  EXPECT_GT(stiff.level, plain.level + 5.0f);
  EXPECT_NEAR(stiff.least_feedforward, stiff.level, 0.5f);
  EXPECT_GT(stiff.least_true_tension, plain.least_true_tension + 5.0);
  EXPECT_LT(stiff.worst_joint_error, 2e-3);
}

TEST(StiffnessTarget, AnUnreachableTargetGivesTheStiffestOnOffer) {
  const Held plain = HoldWithTarget(0.0f);
  const Held most = HoldWithTarget(plain.stiffness * 2.0f);
  std::printf(
      "target %.0f N mm/rad: %.0f at %.1f N (true tensions from %.1f N)\n",
      plain.stiffness * 2.0, most.stiffness, most.level,
      most.least_true_tension);
  EXPECT_LT(most.stiffness, plain.stiffness * 2.0f);
  EXPECT_GT(most.stiffness, plain.stiffness);
  EXPECT_GT(most.level, 100.0f);  // far up the range, within T_max
  EXPECT_LT(most.worst_joint_error, 2e-3) << "the hold goes on";
}

}  // namespace
}  // namespace cdra::sim
