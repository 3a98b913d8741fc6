// The stiffness target of the optimiser (stiff_tensions.h): K with the
// tension term of (4.11) kept, k_i = (k' + t_i) / l_i, and the lowest lower
// level whose minimum-norm optimum (§5.3.1) reaches lambda_min(K) >= target,
// checked against a scan of the levels written out here.
#include "cdra/core/stiff_tensions.h"

#include <gtest/gtest.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/rotation.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

constexpr double kC0 = 24.5;   // 0x2070 sub 1, N
constexpr double kTMax = 200;  // the command's maximum, N
constexpr double kSoft = 500;  // k' of a soft cable (N): where tensions count

struct Pose {
  StructureMatrix<double> A;
  CableVector<double> lengths;
};

// The shoulder tilted off home: six cables, r = 3.
Pose Shoulder() {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kShoulder];
  const CableState<double> s =
      ComputeCables(g, Mat3<double>(Rz(0.3) * Ry(0.4) * Rz(-0.1)));
  return {Structure(g, s), s.length};
}

double StiffnessAt(const Pose& p, double k_prime, double level) {
  const TensionSolution<double> t = MinimumNormTensions(
      p.A, WrenchVector<double>::Zero(3).eval(), level, kTMax);
  if (t.status != TensionStatus::kOptimal) return -1.0;
  return MinimumStiffness(Stiffness(p.A, p.lengths, k_prime, t.tensions));
}

TEST(StiffTensionsTest, TensionsStiffenTheCablesAsTheyStretch) {
  const Pose p = Shoulder();
  const CableVector<double> t = CableVector<double>::Constant(6, 100.0);
  // The tension term adds A diag(t_i / l_i) A^T to k' A L^-1 A^T (4.12).
  const StiffnessMatrix<double> with = Stiffness(p.A, p.lengths, kSoft, t);
  const StiffnessMatrix<double> without = Stiffness(p.A, p.lengths, kSoft);
  const StiffnessMatrix<double> term = Stiffness(p.A, p.lengths, 100.0);
  EXPECT_LT((with - without - term).norm(), 1e-9 * with.norm());
  EXPECT_GT(MinimumStiffness(with), MinimumStiffness(without));
}

TEST(StiffTensionsTest, NoTargetIsTheOptimumAtTheLowerLevel) {
  const Pose p = Shoulder();
  const WrenchVector<double> D = WrenchVector<double>::Zero(3);
  const StiffTensions<double> s =
      TensionsForStiffness(p.A, D, p.lengths, kSoft, kC0, kTMax, 0.0);
  const TensionSolution<double> plain = MinimumNormTensions(p.A, D, kC0, kTMax);
  ASSERT_TRUE(s.target_met);
  EXPECT_EQ(s.level, kC0);
  EXPECT_LT((s.solution.tensions - plain.tensions).norm(), 1e-12);
}

// Without a load the optimum at level c is c times the one at 1, so its
// stiffness rises with c, and the level found is the lowest that meets the
// target, to the bisection's resolution.
TEST(StiffTensionsTest, TheLevelFoundIsTheLowestThatMeetsTheTarget) {
  const Pose p = Shoulder();
  const double soft = StiffnessAt(p, kSoft, kC0);
  const double stiff = StiffnessAt(p, kSoft, 60.0);
  ASSERT_GT(stiff, soft * 1.02) << "the tensions should count with k' = 500";
  const double target = 0.5 * (soft + stiff);
  const StiffTensions<double> s =
      TensionsForStiffness(p.A, WrenchVector<double>::Zero(3).eval(), p.lengths,
                           kSoft, kC0, kTMax, target);
  ASSERT_TRUE(s.target_met);
  EXPECT_GE(s.stiffness, target);
  double lowest = kC0;  // by a scan at 0.01 N
  while (StiffnessAt(p, kSoft, lowest) < target) lowest += 0.01;
  EXPECT_NEAR(s.level, lowest, (kTMax - kC0) / 4096 + 0.01);
  EXPECT_GE(s.solution.tensions.minCoeff(), s.level - 1e-9);
}

// A target beyond any feasible level: the stiffest optimum on offer,
// marked as missing it (within the bisection's resolution of the highest
// feasible level's stiffness).
TEST(StiffTensionsTest, AnUnreachableTargetGivesTheStiffestFeasible) {
  const Pose p = Shoulder();
  double top = kC0;  // the highest feasible level, by a scan
  while (StiffnessAt(p, kSoft, top + 0.01) >= 0.0) top += 0.01;
  const double most = StiffnessAt(p, kSoft, top);
  const StiffTensions<double> s =
      TensionsForStiffness(p.A, WrenchVector<double>::Zero(3).eval(), p.lengths,
                           kSoft, kC0, kTMax, 2.0 * most);
  EXPECT_FALSE(s.target_met);
  ASSERT_EQ(s.solution.status, TensionStatus::kOptimal);
  EXPECT_NEAR(s.stiffness, most, 0.01 * most);
  EXPECT_LE(s.solution.tensions.maxCoeff(), kTMax + 1e-9);
}

// With the cables of §5.2.1 (k' = 5e4 N) the tensions move K by under
// 0.5 % (t / k' <= 250 / 5e4): the geometry decides.
TEST(StiffTensionsTest, WithTheThesisCablesTheTensionsBarelyCount) {
  const Pose p = Shoulder();
  const double at_c0 = StiffnessAt(p, 5e4, kC0);
  const double at_60 = StiffnessAt(p, 5e4, 60.0);
  EXPECT_GT(at_60, at_c0);
  EXPECT_LT(at_60 / at_c0 - 1.0, 0.005);
}

// The float the firmware runs finds the same level.
TEST(StiffTensionsTest, FloatAgreesWithDouble) {
  const Pose p = Shoulder();
  const double target =
      0.5 * (StiffnessAt(p, kSoft, kC0) + StiffnessAt(p, kSoft, 60.0));
  const StiffTensions<double> d =
      TensionsForStiffness(p.A, WrenchVector<double>::Zero(3).eval(), p.lengths,
                           kSoft, kC0, kTMax, target);
  const StiffTensions<float> f =
      TensionsForStiffness(StructureMatrix<float>(p.A.cast<float>()),
                           WrenchVector<float>::Zero(3).eval(),
                           CableVector<float>(p.lengths.cast<float>()), 500.0f,
                           static_cast<float>(kC0), static_cast<float>(kTMax),
                           static_cast<float>(target));
  EXPECT_TRUE(f.target_met);
  EXPECT_NEAR(f.level, d.level, 0.2);
}

}  // namespace
}  // namespace cdra::core
