// The Ceres arm POE calibration (arm_poe_calibration.h) on the thesis's
// simulation (§6.4.4): noise-free recovery, the gauge (elbow-axis screw
// assigned to T_SBe), the identifiability report, accuracy with FARO-like
// noise (§6.4.5) and the covariance against a Monte Carlo spread.
#include "cdra/calibration/arm_poe_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "arm_test_support.h"

namespace cdra::calibration {
namespace {

using testing::ElbowScrew;
using testing::Nominal;
using testing::Table61Preset;

std::vector<Eigen::Matrix<double, 7, 1>> Joints(int m, unsigned seed) {
  std::mt19937 rng(seed);
  return testing::RandomJoints(Nominal(), m, &rng);
}

std::vector<ArmPose> Poses(const Vector24& preset, int m, unsigned seed) {
  return testing::Simulate(Nominal(), preset, Joints(m, seed));
}

TEST(ArmPoeCalibration, NoiseFreeReproducesHeldOutPoses) {
  const Vector24 preset = Table61Preset();
  const ArmGeometry<double> actual = WithErrors(Nominal(), preset);
  for (int m : {5, 20}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const std::vector<ArmPose> poses = Poses(preset, m, seed);
      const std::vector<ArmPose> verify = Poses(preset, 30, seed + 50);
      const ArmPoeResult r = ArmPoeCalibrate(Nominal(), poses, verify);
      EXPECT_TRUE(r.converged) << r.message;
      EXPECT_LT(r.verify_after.position_mm, 1e-9) << r.message;
      EXPECT_LT(r.verify_after.rotation_rad, 1e-12);
      EXPECT_GT(r.verify_before.position_mm, 10.0);
      // Identifiable: T_OBs and T_WF exactly; the held components are 0.
      EXPECT_LT((r.errors.head<6>() - preset.head<6>()).norm(), 1e-9);
      EXPECT_LT((r.errors.tail<6>() - preset.tail<6>()).norm(), 1e-9);
      EXPECT_EQ(r.errors(6 * kWristMount + 1), 0.0);
      EXPECT_EQ(r.errors(6 * kWristMount + 4), 0.0);
      // T_SBe and T_EBw are the actual ones moved by an elbow-axis screw.
      const Vec6<double> xi = ElbowScrew(actual, r.calibrated);
      EXPECT_LT(
          std::abs(xi(0)) + std::abs(xi(2)) + std::abs(xi(3)) + std::abs(xi(5)),
          1e-9);
      const RigidTransform<double> wrist =
          core::ExpSe3<double>(-xi) * actual.mount[core::kWrist];
      EXPECT_LT((wrist.p - r.calibrated.mount[core::kWrist].p).norm(), 1e-9);
      EXPECT_LT((wrist.R - r.calibrated.mount[core::kWrist].R).norm(), 1e-11);
      EXPECT_EQ(r.identifiability.rank, 22);
      EXPECT_TRUE(r.covariance_ok);
      if (m == 5 && seed == 1u) {
        std::printf(
            "noise-free m=5: %d iterations, held-out dp %.2e mm dR %.2e rad "
            "(before %.2f mm, %.4f rad); xi y %.4f mm ry %.5f rad\n",
            r.iterations, r.verify_after.position_mm,
            r.verify_after.rotation_rad, r.verify_before.position_mm,
            r.verify_before.rotation_rad, xi(1), xi(4));
      }
    }
  }
}

TEST(ArmPoeCalibration, GaugeIsTheHeldWristComponents) {
  // The unique gauge-fixed solution does not depend on the poses.
  const Vector24 preset = Table61Preset();
  const ArmPoeResult a = ArmPoeCalibrate(Nominal(), Poses(preset, 6, 4));
  const ArmPoeResult b = ArmPoeCalibrate(Nominal(), Poses(preset, 25, 5));
  EXPECT_LT((a.errors - b.errors).norm(), 1e-9);
  ASSERT_EQ(a.held.size(), 2u);
  EXPECT_EQ(ArmPoeParameterName(a.held[0]), "wrist.y");
  EXPECT_EQ(ArmPoeParameterName(a.held[1]), "wrist.ry");
}

TEST(ArmPoeCalibration, IdentifiabilityNamesTheElbowAxisScrews) {
  const ArmPoeResult r =
      ArmPoeCalibrate(Nominal(), Poses(Table61Preset(), 8, 6));
  const ArmPoeIdentifiability& id = r.identifiability;
  EXPECT_EQ(id.rank, 22);
  ASSERT_EQ(id.singular_values.size(), 24);
  ASSERT_EQ(id.unidentifiable.size(), 2u);
  EXPECT_NE(id.unidentifiable[0].find("rotation about the elbow axis"),
            std::string::npos);
  EXPECT_NE(id.unidentifiable[1].find("translation along the elbow axis"),
            std::string::npos);
  EXPECT_EQ(id.null_space.cols(), 2);
  std::printf("weighted singular values: largest %.3g, 22nd %.3g, 23rd %.3g\n",
              id.singular_values(0), id.singular_values(21),
              id.singular_values(22));
}

TEST(ArmPoeCalibration, ElbowAtOneAngleLosesSixMore) {
  // With alpha never moving, T_SBe Ry(alpha) T_EBw is one fixed transform:
  // only 6 of the 12 middle parameters are seen (rank 18).
  std::vector<Eigen::Matrix<double, 7, 1>> joints = Joints(10, 7);
  for (auto& q : joints) q(3) = 0.7;
  const std::vector<ArmPose> poses =
      testing::Simulate(Nominal(), Table61Preset(), joints);
  ArmPoeOptions o;
  o.compute_covariance = false;
  const ArmPoeResult r = ArmPoeCalibrate(Nominal(), poses, {}, o);
  EXPECT_EQ(r.identifiability.rank, 18);
  ASSERT_EQ(r.identifiability.unidentifiable.size(), 6u);
  EXPECT_NE(r.identifiability.unidentifiable[2].find("no effect"),
            std::string::npos);
  EXPECT_LT(r.after.position_mm, 1e-9);  // still fits the poses it has
}

TEST(ArmPoeCalibration, WithoutTheGaugeStillFits) {
  const Vector24 preset = Table61Preset();
  ArmPoeOptions o;
  o.hold_unidentifiable = false;
  const ArmPoeResult r =
      ArmPoeCalibrate(Nominal(), Poses(preset, 10, 8), Poses(preset, 20, 9), o);
  EXPECT_TRUE(r.held.empty());
  EXPECT_LT(r.verify_after.position_mm, 1e-9);
  EXPECT_EQ(r.identifiability.rank, 22);
}

struct NoiseCase {
  double sigma_p;
  double sigma_r;
};

TEST(ArmPoeCalibration, NoisyHeldOutErrorWithinThreeTimesTheNoise) {
  // A FARO arm of 80 um (§6.4.5), 30 poses, position only and with the
  // calibration block's rotation noise.
  const Vector24 preset = Table61Preset();
  for (const NoiseCase c : {NoiseCase{0.08, 0.0}, NoiseCase{0.08, 0.0008}}) {
    std::mt19937 rng(10);
    const std::vector<ArmPose> truth_verify = Poses(preset, 50, 11);
    const std::vector<ArmPose> poses =
        testing::AddNoise(Poses(preset, 30, 12), c.sigma_p, c.sigma_r, &rng);
    const std::vector<ArmPose> verify =
        testing::AddNoise(truth_verify, c.sigma_p, c.sigma_r, &rng);
    const ArmPoeResult r = ArmPoeCalibrate(Nominal(), poses, verify);
    const Deviation model = DeviationOf(r.calibrated, truth_verify);
    std::printf(
        "noise %.2f mm %.4f rad, m=30: held-out dp %.3f mm dR %.5f rad "
        "(measured); model vs truth dp %.3f mm dR %.6f rad; chi2/dof %.2f\n",
        c.sigma_p, c.sigma_r, r.verify_after.position_mm,
        r.verify_after.rotation_rad, model.position_mm, model.rotation_rad,
        r.chi2_per_dof);
    // Against the noisy held-out measurements: the noise itself is
    // sqrt(3) sigma_p in dp.
    EXPECT_LT(r.verify_after.position_mm, 3.0 * std::sqrt(3.0) * c.sigma_p);
    // The model against the true tool poses: well within the noise.
    EXPECT_LT(model.position_mm, 3.0 * c.sigma_p);
    EXPECT_LT(model.position_mm, r.verify_after.position_mm);
  }
}

TEST(ArmPoeCalibration, RobustLossResistsAnOutlier) {
  const Vector24 preset = Table61Preset();
  std::mt19937 rng(13);
  std::vector<ArmPose> poses =
      testing::AddNoise(Poses(preset, 20, 14), 0.08, 0.0008, &rng);
  poses[3].measured.p += Vec3<double>(5.0, -3.0, 2.0);  // a mis-read pose
  const std::vector<ArmPose> truth = Poses(preset, 40, 15);
  ArmPoeOptions plain;
  ArmPoeOptions cauchy;
  cauchy.loss = RobustLoss::kCauchy;
  ArmPoeOptions huber;
  huber.loss = RobustLoss::kHuber;
  const double e_plain =
      DeviationOf(ArmPoeCalibrate(Nominal(), poses, {}, plain).calibrated,
                  truth)
          .position_mm;
  const double e_cauchy =
      DeviationOf(ArmPoeCalibrate(Nominal(), poses, {}, cauchy).calibrated,
                  truth)
          .position_mm;
  const double e_huber =
      DeviationOf(ArmPoeCalibrate(Nominal(), poses, {}, huber).calibrated,
                  truth)
          .position_mm;
  std::printf(
      "outlier: model vs truth dp %.3f (plain) %.3f (Huber) %.3f "
      "(Cauchy) mm\n",
      e_plain, e_huber, e_cauchy);
  EXPECT_LT(e_cauchy, 0.5 * e_plain);
  EXPECT_LT(e_huber, e_plain);
}

TEST(ArmPoeCalibration, CovarianceMatchesMonteCarloSpread) {
  // The one-sigma values of ceres::Covariance against the spread of 300
  // noisy calibrations of the same 20 poses, within 20 %.
  const Vector24 preset = Table61Preset();
  const std::vector<ArmPose> truth = Poses(preset, 20, 16);
  const ArmPoeOptions options;  // sigmas 0.08 mm, 0.0008 rad
  const ArmPoeResult nominal_fit = ArmPoeCalibrate(Nominal(), truth);
  ASSERT_TRUE(nominal_fit.covariance_ok);
  ArmPoeOptions fast = options;
  fast.compute_covariance = false;
  std::mt19937 rng(17);
  const int trials = 300;
  Vector24 sum = Vector24::Zero(), sum2 = Vector24::Zero();
  double chi2 = 0.0;
  for (int t = 0; t < trials; ++t) {
    const ArmPoeResult r =
        ArmPoeCalibrate(Nominal(),
                        testing::AddNoise(truth, options.position_sigma_mm,
                                          options.rotation_sigma_rad, &rng),
                        {}, fast);
    const Vector24 d = r.errors - nominal_fit.errors;
    sum += d;
    sum2 += d.cwiseProduct(d);
    chi2 += r.chi2_per_dof;
  }
  const Vector24 mean = sum / trials;
  const Vector24 spread =
      (sum2 / trials - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  double worst = 1.0;
  for (int k = 0; k < 24; ++k) {
    if (k == 6 * kWristMount + 1 || k == 6 * kWristMount + 4) {
      EXPECT_EQ(nominal_fit.sigma(k), 0.0);
      EXPECT_EQ(spread(k), 0.0);
      continue;
    }
    const double ratio = spread(k) / nominal_fit.sigma(k);
    if (std::abs(ratio - 1.0) > std::abs(worst - 1.0)) worst = ratio;
    EXPECT_NEAR(ratio, 1.0, 0.2) << ArmPoeParameterName(k);
  }
  std::printf(
      "Monte Carlo (%d trials, m=20): worst spread/sigma %.3f; sigma "
      "shoulder.x %.4f mm, elbow.ry %.6f rad, tool.z %.4f mm; mean chi2/dof "
      "%.3f\n",
      trials, worst, nominal_fit.sigma(0), nominal_fit.sigma(10),
      nominal_fit.sigma(20), chi2 / trials);
  EXPECT_NEAR(chi2 / trials, 1.0, 0.1);
}

}  // namespace
}  // namespace cdra::calibration

namespace cdra::calibration {
namespace {

// The worst spread/sigma over the free parameters in `trials` noisy
// calibrations with the residual referred to `point`.
double WorstSpreadRatio(ResidualPoint point, int trials) {
  const std::vector<ArmPose> truth = Poses(Table61Preset(), 20, 18);
  ArmPoeOptions options;
  options.point = point;
  const ArmPoeResult fit = ArmPoeCalibrate(Nominal(), truth, {}, options);
  ArmPoeOptions fast = options;
  fast.compute_covariance = false;
  std::mt19937 rng(19);
  Vector24 sum2 = Vector24::Zero();
  for (int t = 0; t < trials; ++t) {
    const ArmPoeResult r = ArmPoeCalibrate(
        Nominal(), testing::AddNoise(truth, 0.08, 0.0008, &rng), {}, fast);
    const Vector24 d = r.errors - fit.errors;
    sum2 += d.cwiseProduct(d);
  }
  double worst = 1.0;
  for (int k = 0; k < 24; ++k) {
    if (fit.sigma(k) == 0.0) continue;  // held
    const double ratio = std::sqrt(sum2(k) / trials) / fit.sigma(k);
    if (std::abs(std::log(ratio)) > std::abs(std::log(worst))) worst = ratio;
  }
  return worst;
}

TEST(ArmPoeCalibration, BaseOriginResidualMisweightsRotationNoise) {
  // (6.48) referred to {O}'s origin: v carries the rotation noise times the
  // tool point's lever arm, which the diagonal weights ignore, so the
  // covariance is wrong by several times; referred to the tool point it is
  // right.
  const double tool_point = WorstSpreadRatio(ResidualPoint::kToolPoint, 100);
  const double base_origin = WorstSpreadRatio(ResidualPoint::kBaseOrigin, 100);
  std::printf("worst spread/sigma: tool point %.2f, base origin %.2f\n",
              tool_point, base_origin);
  EXPECT_NEAR(tool_point, 1.0, 0.25);
  EXPECT_GT(base_origin, 2.0);
}

}  // namespace
}  // namespace cdra::calibration
