// Arm FK (§3.4.1a): module FKs chained by (3.35).
#include "cdra/core/arm_fk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cdra/generated/prototype_arm.h"
#include "fk_test_support.h"

namespace cdra::core {
namespace {

using testing_support::AddNoise;
using testing_support::PointError;
using testing_support::RandomFeasibleJoints;
using testing_support::RoundTripTol;

template <typename T>
class ArmFkTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ArmFkTest, Scalars);

// A random feasible arm configuration: its three rotations and lengths.
template <typename T>
struct ArmSample {
  Mat3<T> rotation[kModuleCount];
  CableVector<T> lengths[kModuleCount];
};

template <typename T>
ArmSample<T> RandomArm(const ArmGeometry<double>& arm, std::mt19937* rng) {
  const ArmGeometry<T> a = arm.Cast<T>();
  ArmSample<T> s;
  for (int k = 0; k < kModuleCount; ++k) {
    const JointVector<double> q = RandomFeasibleJoints(arm.module[k], rng);
    s.rotation[k] = ModuleRotation(a.module[k], JointVector<T>(q.cast<T>()));
    s.lengths[k] = CableLengths(a.module[k], s.rotation[k]);
  }
  return s;
}

// The tool's displacement error (mm) including its orientation: the
// largest error of the tool point and of points 100 mm out along its axes.
template <typename T>
double ToolError(const RigidTransform<T>& a, const RigidTransform<T>& b) {
  double worst = static_cast<double>((a.p - b.p).norm());
  const Mat3<T> d = a.R - b.R;
  for (int i = 0; i < 3; ++i) {
    worst = std::max(
        worst, static_cast<double>((a.p - b.p + T(100) * d.col(i)).norm()));
  }
  return worst;
}

TYPED_TEST(ArmFkTest, RoundTripsOnRandomFeasibleConfigurations) {
  using T = TypeParam;
  const ArmGeometry<double> arm_d = generated::PrototypeArm<double>();
  const ArmGeometry<T> arm = arm_d.Cast<T>();
  std::mt19937 rng(41);
  for (int trial = 0; trial < 300; ++trial) {
    const ArmSample<T> s = RandomArm<T>(arm_d, &rng);
    const ArmFkResult<T> fk = SolveArmFk(arm, s.lengths);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    const RigidTransform<T> expected = ToolPose(
        arm, s.rotation[kShoulder], s.rotation[kElbow], s.rotation[kWrist]);
    // The tool sits up to ~575 mm from the shoulder: module rotation errors
    // at the round-trip bound grow by that lever.
    EXPECT_LT(ToolError(fk.tool_pose, expected), 10 * RoundTripTol<T>());
    for (int k = 0; k < kModuleCount; ++k) {
      EXPECT_LT(PointError(arm.module[k], fk.rotation[k], s.rotation[k]),
                RoundTripTol<T>());
    }
    EXPECT_LT(static_cast<double>(fk.residual), RoundTripTol<T>());
    EXPECT_TRUE(fk.tension_closed);
  }
}

TYPED_TEST(ArmFkTest, ResidualIsTheWorstModule) {
  using T = TypeParam;
  const ArmGeometry<double> arm_d = generated::PrototypeArm<double>();
  const ArmGeometry<T> arm = arm_d.Cast<T>();
  std::mt19937 rng(43);
  ArmSample<T> s = RandomArm<T>(arm_d, &rng);
  s.lengths[kWrist] = AddNoise(s.lengths[kWrist], 0.2, &rng);
  const ArmFkResult<T> fk = SolveArmFk(arm, s.lengths);
  ASSERT_EQ(fk.status, FkStatus::kOk);
  const ModuleFkResult<T> wrist = SolveModuleFk(
      arm.module[kWrist], s.lengths[kWrist], Mat3<T>(Mat3<T>::Identity()));
  EXPECT_EQ(static_cast<double>(fk.residual),
            static_cast<double>(wrist.residual));
  EXPECT_GT(static_cast<double>(fk.residual), 0.01);
}

TYPED_TEST(ArmFkTest, AModuleWithoutAPoseSpoilsTheArm) {
  using T = TypeParam;
  const ArmGeometry<double> arm_d = generated::PrototypeArm<double>();
  const ArmGeometry<T> arm = arm_d.Cast<T>();
  std::mt19937 rng(47);
  ArmSample<T> s = RandomArm<T>(arm_d, &rng);
  s.lengths[kElbow](1) = std::numeric_limits<T>::quiet_NaN();
  ArmFkResult<T> fk = SolveArmFk(arm, s.lengths);
  EXPECT_EQ(fk.status, FkStatus::kBadInput);
  EXPECT_TRUE(std::isnan(static_cast<double>(fk.residual)));
  EXPECT_TRUE(std::isnan(static_cast<double>(fk.tool_pose.p.x())));
  // kBadInput outranks kNoSolution elsewhere.
  s.lengths[kShoulder].setConstant(T(1000));
  fk = SolveArmFk(arm, s.lengths);
  EXPECT_EQ(fk.status, FkStatus::kBadInput);
  s = RandomArm<T>(arm_d, &rng);
  s.lengths[kShoulder].setConstant(T(1000));
  EXPECT_EQ(SolveArmFk(arm, s.lengths).status, FkStatus::kNoSolution);
  s = RandomArm<T>(arm_d, &rng);
  s.lengths[kWrist].conservativeResize(5);
  EXPECT_EQ(SolveArmFk(arm, s.lengths).status, FkStatus::kBadInput);
}

TEST(ArmFkStatus, WorstModuleWins) {
  EXPECT_EQ(WorseStatus(FkStatus::kOk, FkStatus::kNotConverged),
            FkStatus::kNotConverged);
  EXPECT_EQ(WorseStatus(FkStatus::kNoSolution, FkStatus::kNotConverged),
            FkStatus::kNoSolution);
  EXPECT_EQ(WorseStatus(FkStatus::kNotConverged, FkStatus::kNoSolution),
            FkStatus::kNoSolution);
  EXPECT_EQ(WorseStatus(FkStatus::kNoSolution, FkStatus::kBadInput),
            FkStatus::kBadInput);
  EXPECT_EQ(WorseStatus(FkStatus::kOk, FkStatus::kOk), FkStatus::kOk);
}

// An arm whose shoulder platform points are all distinct needs the numeric
// path, started from the given initial guesses.
TYPED_TEST(ArmFkTest, InitialGuessesServeTheNumericPath) {
  using T = TypeParam;
  ArmGeometry<double> arm_d = generated::PrototypeArm<double>();
  for (int i = 0; i < 6; i += 2) arm_d.module[kShoulder].platform(2, i) += 3.0;
  ASSERT_FALSE(SupportsTetrahedronFk(arm_d.module[kShoulder]));
  const ArmGeometry<T> arm = arm_d.Cast<T>();
  std::mt19937 rng(53);
  for (int trial = 0; trial < 50; ++trial) {
    const ArmSample<T> s = RandomArm<T>(arm_d, &rng);
    const Mat3<T> guess[kModuleCount] = {
        Mat3<T>(Rz<T>(T(0.05)) * s.rotation[kShoulder]), Mat3<T>::Identity(),
        Mat3<T>::Identity()};
    const ArmFkResult<T> fk = SolveArmFk(arm, s.lengths, guess);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    EXPECT_LT(PointError(arm.module[kShoulder], fk.rotation[kShoulder],
                         s.rotation[kShoulder]),
              RoundTripTol<T>());
    EXPECT_LT(static_cast<double>(fk.residual), RoundTripTol<T>());
  }
}

}  // namespace
}  // namespace cdra::core
