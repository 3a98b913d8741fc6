// The thesis's arm calibration (thesis_arm_calibration.h, §6.4.3) on its
// simulation (§6.4.4, Table 6.1): the rank of the stacked D (6.50), the two
// unidentifiable elbow-axis screws, Table 6.1's partly recovered middle
// transforms, and the convergence of dp, dR (6.61-6.62) of Fig. 6.14.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "arm_test_support.h"
#include "cdra/calibration/thesis_arm_calibration.h"

namespace cdra::calibration {
namespace {

using testing::ElbowScrew;
using testing::Nominal;
using testing::Table61Identified;
using testing::Table61Preset;

std::vector<ArmPose> Poses(const Vector24& preset, int m, unsigned seed) {
  std::mt19937 rng(seed);
  return testing::Simulate(Nominal(), preset,
                           testing::RandomJoints(Nominal(), m, &rng));
}

TEST(ThesisArmCalibration, StackedJacobianHasRank22) {
  // m = 4 is the thesis's lower bound (6.50), 5 its choice (§6.4.4).
  for (int m : {4, 5, 20, 100}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const StackedModel s = Stack(Nominal(), Poses(Table61Preset(), m, seed));
      const LeastSquaresStep step = PseudoInverseSolve(s, 1e-10);
      EXPECT_EQ(step.rank, 22) << "m = " << m;
      // A clear gap: the 22nd singular value is far from rounding (the
      // columns mix mm and rad, and lever arms of up to ~650 mm).
      EXPECT_GT(step.singular_values(21), 1e-7 * step.singular_values(0));
      EXPECT_LT(step.singular_values(22), 1e-12 * step.singular_values(0));
    }
  }
}

TEST(ThesisArmCalibration, ElbowAxisScrewsSpanTheNullSpace) {
  // (Ad_{T_SBe} xi, -xi) in the elbow and wrist mount slots is in the null
  // space of every D, at the nominal and at a perturbed model.
  for (const Vector24& at : {Vector24::Zero().eval(), Table61Preset()}) {
    const ArmGeometry<double> arm = WithErrors(Nominal(), at);
    const Eigen::Matrix<double, 24, 2> n = ElbowAxisDirections(arm);
    const StackedModel s = Stack(arm, Poses(Table61Preset(), 20, 7));
    EXPECT_LT((s.d * n).norm(), 1e-10 * s.d.norm() * n.norm());
    // And the exact (finite) screw leaves every tool pose unchanged.
    Vec6<double> xi = Vec6<double>::Zero();
    xi(1) = 3.0;  // mm along y
    xi(4) = 0.2;  // rad about y
    ArmGeometry<double> moved = arm;
    moved.mount[core::kElbow] = arm.mount[core::kElbow] * core::ExpSe3(xi);
    moved.mount[core::kWrist] =
        core::ExpSe3<double>(-xi) * arm.mount[core::kWrist];
    for (const ArmPose& p : Poses(Table61Preset(), 10, 8)) {
      const RigidTransform<double> a = ModelToolPose(arm, p);
      const RigidTransform<double> b = ModelToolPose(moved, p);
      EXPECT_LT((a.p - b.p).norm(), 1e-10);
      EXPECT_LT((a.R - b.R).norm(), 1e-12);
    }
  }
}

TEST(ThesisArmCalibration, Table61IsThePresetMovedByAnElbowAxisScrew) {
  // Table 6.1's identified T_SBe and T_EBw differ from the presets by one
  // screw xi about/along the elbow's y axis (to the table's four decimals):
  // T^c_SBe = T^a_SBe exp(xi^), T^c_EBw = exp(-xi^) T^a_EBw.
  const ArmGeometry<double> actual = WithErrors(Nominal(), Table61Preset());
  const ArmGeometry<double> thesis = WithErrors(Nominal(), Table61Identified());
  const Vec6<double> xi = ElbowScrew(actual, thesis);
  std::printf("Table 6.1 screw xi = (%.4f, %.4f, %.4f, %.6f, %.6f, %.6f)\n",
              xi(0), xi(1), xi(2), xi(3), xi(4), xi(5));
  EXPECT_NEAR(xi(1), -0.2243, 5e-4);   // mm along y
  EXPECT_NEAR(xi(4), 0.001602, 2e-5);  // rad about y
  // The other four components are the table's rounding: 0.5e-4 rad of
  // T_SBe's rotation reaches 300 mm x 0.5e-4 = 0.015 mm in x.
  EXPECT_LT(std::abs(xi(0)), 0.015);
  EXPECT_LT(std::abs(xi(2)), 1e-3);
  EXPECT_LT(std::abs(xi(3)), 1e-4);
  EXPECT_LT(std::abs(xi(5)), 1e-4);
  // The pure screw reproduces the identified T_EBw to the table's digits.
  Vec6<double> pure = Vec6<double>::Zero();
  pure(1) = xi(1);
  pure(4) = xi(4);
  ArmGeometry<double> moved = actual;
  moved.mount[core::kWrist] =
      core::ExpSe3<double>(-pure) * actual.mount[core::kWrist];
  moved.mount[core::kElbow] = actual.mount[core::kElbow] * core::ExpSe3(pure);
  const Vector24 predicted = ErrorsBetween(Nominal(), moved);
  const Vector24 table = Table61Identified();
  // (xi, taken from the rounded T_SBe, is itself good to ~2e-4 mm in y).
  for (int k = 12; k < 18; ++k) {
    EXPECT_NEAR(predicted(k), table(k), 3e-4) << ArmPoeParameterName(k);
  }
  // ... and T_SBe's, up to that x rounding.
  for (int k = 6; k < 12; ++k) {
    EXPECT_NEAR(predicted(k), table(k), k == 6 ? 0.015 : 3e-4)
        << ArmPoeParameterName(k);
  }
  // To first order: dx of T_SBe = -300 mm x d(theta_y), dy and d(theta_y)
  // of T_SBe and T_EBw opposite.
  const Vector24 diff = table - Table61Preset();
  EXPECT_NEAR(diff(6), -300.0 * diff(10), 0.02);  // -0.4804 vs -0.48
  EXPECT_NEAR(diff(7), -diff(13), 1e-3);          // -0.2237 vs 0.2243
  EXPECT_NEAR(diff(10), -diff(16), 1e-4);         // 0.0016 vs -0.0016
}

TEST(ThesisArmCalibration, RecoversTable61UpToTheElbowScrew) {
  // §6.4.4 with m = 5 (and more): T_OBs and T_WF exactly, T_SBe and T_EBw up
  // to a screw about/along the elbow axis, the tool poses exactly.
  const Vector24 preset = Table61Preset();
  const ArmGeometry<double> actual = WithErrors(Nominal(), preset);
  for (int m : {5, 20}) {
    for (unsigned seed : {11u, 12u, 13u}) {
      const std::vector<ArmPose> poses = Poses(preset, m, seed);
      const ThesisArmCalibrationResult r = ThesisArmCalibrate(Nominal(), poses);
      EXPECT_TRUE(r.converged);
      EXPECT_EQ(r.rank, 22);
      EXPECT_LT((r.errors.head<6>() - preset.head<6>()).norm(), 1e-9);
      EXPECT_LT((r.errors.tail<6>() - preset.tail<6>()).norm(), 1e-9);
      const Vec6<double> xi = ElbowScrew(actual, r.calibrated);
      EXPECT_LT(
          std::abs(xi(0)) + std::abs(xi(2)) + std::abs(xi(3)) + std::abs(xi(5)),
          1e-9);
      const RigidTransform<double> wrist =
          core::ExpSe3<double>(-xi) * actual.mount[core::kWrist];
      EXPECT_LT((wrist.p - r.calibrated.mount[core::kWrist].p).norm(), 1e-9);
      EXPECT_LT((wrist.R - r.calibrated.mount[core::kWrist].R).norm(), 1e-11);
      // Fig. 6.14: dp and dR to ~0 in a few iterations (Table 6.1's errors,
      // up to 8.9 mm and 0.17 rad, are larger than its +-1 mm, +-0.05 rad:
      // five here; Gauss-Newton on a zero residual converges
      // quadratically).
      ASSERT_GE(r.history.size(), 6u);
      EXPECT_LT(r.history[5].position_mm, 1e-9);
      EXPECT_LT(r.history[5].rotation_rad, 1e-12);
      // Verification on a second set (§6.4.4 step 5).
      const Deviation v =
          DeviationOf(r.calibrated, Poses(preset, 20, seed + 100));
      EXPECT_LT(v.position_mm, 1e-9);
      EXPECT_LT(v.rotation_rad, 1e-12);
      if (m == 5 && seed == 11u) {
        std::printf("m=5: iterations %d, xi = (y %.4f mm, ry %.5f rad)\n",
                    r.iterations, xi(1), xi(4));
        for (size_t k = 0; k < r.history.size(); ++k) {
          std::printf("  iteration %zu: dp %.3e mm, dR %.3e rad\n", k,
                      r.history[k].position_mm, r.history[k].rotation_rad);
        }
      }
    }
  }
}

TEST(ThesisArmCalibration, RecoversThesisRangeErrorsInFourIterations) {
  // §6.4.4: errors uniform within +-1 mm and +-0.05 rad, recovered "within
  // three to four iterations".
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector24 preset = testing::RandomErrors(1.0, 0.05, &rng);
    const std::vector<ArmPose> poses = Poses(preset, 5, 30 + trial);
    const ThesisArmCalibrationResult r = ThesisArmCalibrate(Nominal(), poses);
    ASSERT_GE(r.history.size(), 5u);
    EXPECT_LT(r.history[3].position_mm, 1e-3);
    EXPECT_LT(r.history[4].position_mm, 1e-9);
    EXPECT_LT(r.history[4].rotation_rad, 1e-12);
  }
}

}  // namespace
}  // namespace cdra::calibration
