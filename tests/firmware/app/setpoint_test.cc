#include "cdra/app/setpoint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cdra/core/cable_kinematics.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;
using core::JointVector;
using testing::FactoryParameters;

constexpr float kDt = 1e-3f;

JointVector<float> Q(std::initializer_list<float> q) {
  JointVector<float> v(static_cast<int>(q.size()));
  int k = 0;
  for (float x : q) v(k++) = x;
  return v;
}

SetpointGenerator Generator(uint8_t node, float joint_rate = 1.0f,
                            float interpolation = 0.004f) {
  const Parameters p = FactoryParameters(node);
  SetpointGenerator::Limits l;
  l.max_cable_speed_mm_s = p.actuation.max_speed_mm_s;
  l.max_joint_rate_rad_s = joint_rate;
  l.interpolation_s = interpolation;
  return SetpointGenerator(ModuleGeometryOf(p), l);
}

CableVector<float> Ik(uint8_t node, const JointVector<float>& q) {
  const core::ModuleGeometry<float> g =
      ModuleGeometryOf(FactoryParameters(node));
  return core::CableLengths(g, core::ModuleRotation(g, q));
}

int Accept(SetpointGenerator& s, const JointVector<float>& q) {
  int joint = -1;
  return static_cast<int>(s.SetJointTarget(q, &joint));
}

// The reference lengths are the core's IK (3.13) of the reference joints.
TEST(SetpointGenerator, LengthsAreTheInverseKinematics) {
  SetpointGenerator s = Generator(testing::kShoulder);
  s.ResetJoints(Q({0.0f, 0.0f, 0.0f}));
  EXPECT_TRUE(s.lengths().isApprox(Ik(testing::kShoulder, Q({0, 0, 0}))));
  ASSERT_EQ(Accept(s, Q({0.3f, 0.2f, -0.1f})), 0);
  for (int k = 0; k < 1000; ++k) s.Step(kDt);
  EXPECT_TRUE(s.at_target());
  EXPECT_TRUE(s.joints().isApprox(Q({0.3f, 0.2f, -0.1f})));
  EXPECT_LT((s.lengths() - Ik(testing::kShoulder, Q({0.3f, 0.2f, -0.1f})))
                .cwiseAbs()
                .maxCoeff(),
            1e-4f);
  EXPECT_FLOAT_EQ(s.rates().cwiseAbs().maxCoeff(), 0.0f);
}

// A small step is spread over one interpolation period (the SYNC period):
// the reference arrives just as the next setpoint would.
TEST(SetpointGenerator, ASetpointIsReachedInOneInterpolationPeriod) {
  SetpointGenerator s = Generator(testing::kElbow, 1.0f, 0.004f);
  s.ResetJoints(Q({0.5f}));
  ASSERT_EQ(Accept(s, Q({0.502f})), 0);  // 0.5 rad/s over 4 ms
  for (int k = 0; k < 3; ++k) {
    s.Step(kDt);
    EXPECT_FALSE(s.at_target());
  }
  s.Step(kDt);
  EXPECT_TRUE(s.at_target());
  EXPECT_FLOAT_EQ(s.joints()(0), 0.502f);
  // The rates are the length change per step: the IK's derivative.
  const CableVector<float> l0 = Ik(testing::kElbow, Q({0.5f}));
  const CableVector<float> l1 = Ik(testing::kElbow, Q({0.502f}));
  EXPECT_NEAR(s.rates()(0), (l1(0) - l0(0)) / 0.004f, 0.05f);
}

TEST(SetpointGenerator, TheJointRateIsLimited) {
  SetpointGenerator s = Generator(testing::kElbow, 0.5f);
  s.ResetJoints(Q({0.0f}));
  ASSERT_EQ(Accept(s, Q({1.0f})), 0);
  float last = 0.0f;
  int steps = 0;
  while (!s.at_target() && steps < 10000) {
    s.Step(kDt);
    EXPECT_LE(s.joints()(0) - last, 0.5f * kDt * 1.0001f);
    last = s.joints()(0);
    ++steps;
  }
  EXPECT_NEAR(steps, 2000, 2);  // 1 rad at 0.5 rad/s
}

// With the joint rate unbounded, no cable's reference ever exceeds the
// spooling speed of the actuation unit, and the path is the same one.
TEST(SetpointGenerator, NoCableExceedsTheSpoolingSpeed) {
  SetpointGenerator s = Generator(testing::kShoulder, 1000.0f);
  s.ResetJoints(Q({0.0f, 0.0f, 0.0f}));
  ASSERT_EQ(Accept(s, Q({1.0f, 1.2f, 0.5f})), 0);
  bool limited = false;
  float fastest = 0.0f;
  for (int k = 0; k < 5000 && !s.at_target(); ++k) {
    s.Step(kDt);
    limited = limited || s.limited();
    fastest = std::fmax(fastest, s.rates().cwiseAbs().maxCoeff());
    // Every intermediate reference is the IK of the reference joints.
    ASSERT_LT((s.lengths() - Ik(testing::kShoulder, s.joints()))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3f);
  }
  EXPECT_TRUE(s.at_target());
  EXPECT_TRUE(limited);
  EXPECT_LE(fastest, 300.0f * 1.0001f);
  EXPECT_GT(fastest, 290.0f);
}

TEST(SetpointGenerator, RefusedTargetsKeepThePreviousOne) {
  SetpointGenerator s = Generator(testing::kShoulder);
  s.ResetJoints(Q({0.0f, 0.0f, 0.0f}));
  ASSERT_EQ(Accept(s, Q({0.2f, 0.3f, 0.1f})), 0);
  int joint = -1;
  EXPECT_EQ(s.SetJointTarget(Q({0.0f, 0.3f, 2.0f}), &joint),
            SetpointResult::kOutOfLimits);
  EXPECT_EQ(joint, 2);
  EXPECT_EQ(s.SetJointTarget(Q({0.0f, -0.1f, 0.0f}), &joint),
            SetpointResult::kOutOfLimits);  // theta >= 0
  EXPECT_EQ(joint, 1);
  EXPECT_EQ(s.SetJointTarget(Q({0.0f, 0.3f}), &joint),
            SetpointResult::kOutOfLimits);  // wrong size
  EXPECT_TRUE(s.joint_target().isApprox(Q({0.2f, 0.3f, 0.1f})));
}

// phi is a direction: with its range the whole circle, going from 3 rad to
// -3 rad is 0.28 rad the short way, not 6 rad through zero.
TEST(SetpointGenerator, PhiGoesTheShortWayRound) {
  SetpointGenerator s = Generator(testing::kShoulder, 1.0f);
  s.ResetJoints(Q({3.0f, 0.5f, 0.0f}));
  ASSERT_EQ(Accept(s, Q({-3.0f, 0.5f, 0.0f})), 0);
  int steps = 0;
  while (!s.at_target() && steps < 10000) {
    s.Step(kDt);
    ++steps;
  }
  const float short_way = 2.0f * static_cast<float>(M_PI) - 6.0f;
  EXPECT_NEAR(steps, short_way / 1e-3f, 3);
  EXPECT_NEAR(std::remainder(s.joints()(0) + 3.0f, 2.0f * M_PI), 0.0, 1e-4);
}

TEST(SetpointGenerator, HoldStopsWhereTheReferenceIs) {
  SetpointGenerator s = Generator(testing::kElbow);
  s.ResetJoints(Q({0.0f}));
  ASSERT_EQ(Accept(s, Q({1.0f})), 0);
  for (int k = 0; k < 300; ++k) s.Step(kDt);
  s.Hold();
  const float held = s.joints()(0);
  EXPECT_NEAR(held, 0.3f, 1e-3f);
  for (int k = 0; k < 300; ++k) s.Step(kDt);
  EXPECT_FLOAT_EQ(s.joints()(0), held);
  EXPECT_TRUE(s.at_target());
  EXPECT_FLOAT_EQ(s.rates().cwiseAbs().maxCoeff(), 0.0f);
}

TEST(SetpointGenerator, CableLengthTargetsKeepTheirProportions) {
  SetpointGenerator s = Generator(testing::kElbow, 1.0f, 0.004f);
  const CableVector<float> l0 = Ik(testing::kElbow, Q({0.0f}));
  s.ResetLengths(l0);
  EXPECT_FALSE(s.joint_mode());
  CableVector<float> target = l0;
  target(0) += 30.0f;  // 30 mm in 4 ms asks 7.5 m/s: limited to 0.3 m/s
  target(1) -= 15.0f;
  ASSERT_TRUE(s.SetLengthTarget(target));
  s.Step(kDt);
  EXPECT_TRUE(s.limited());
  EXPECT_NEAR(s.rates()(0), 300.0f, 1e-2f);
  EXPECT_NEAR(s.rates()(1), -150.0f, 1e-2f);
  for (int k = 0; k < 200; ++k) s.Step(kDt);
  EXPECT_TRUE(s.at_target());
  EXPECT_TRUE(s.lengths().isApprox(target));
  CableVector<float> bad = target;
  bad(1) = std::nanf("");
  EXPECT_FALSE(s.SetLengthTarget(bad));
  bad(1) = -1.0f;
  EXPECT_FALSE(s.SetLengthTarget(bad));
}

}  // namespace
}  // namespace cdra::app
