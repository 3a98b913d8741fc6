// The arm POE cost functor (arm_poe_residual.h): zero at the actual arm,
// equal to the thesis's error twist (6.48), and its autodiff Jacobian (Jets
// through core::ToolPose, ExpSe3, LogSe3) against central differences.
#include "cdra/calibration/arm_poe_residual.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "arm_test_support.h"
#include "cdra/calibration/thesis_arm_calibration.h"

namespace cdra::calibration {
namespace {

using testing::Nominal;
using testing::Table61Preset;

std::vector<ArmPose> SomePoses(int m, unsigned seed, const Vector24& preset) {
  std::mt19937 rng(seed);
  const ArmGeometry<double> arm = Nominal();
  return testing::Simulate(arm, preset, testing::RandomJoints(arm, m, &rng));
}

// Evaluates a cost function at the four blocks of x, with Jacobians.
Eigen::Matrix<double, 6, 24> Evaluate(const ceres::CostFunction& f,
                                      const Vector24& x, Vec6<double>* r) {
  const double* blocks[4] = {x.data(), x.data() + 6, x.data() + 12,
                             x.data() + 18};
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> j[4];
  double* jac[4] = {j[0].data(), j[1].data(), j[2].data(), j[3].data()};
  EXPECT_TRUE(f.Evaluate(blocks, r->data(), jac));
  Eigen::Matrix<double, 6, 24> out;
  for (int i = 0; i < 4; ++i) out.block<6, 6>(0, 6 * i) = j[i];
  return out;
}

TEST(ArmPoeResidual, ZeroAtTheActualErrors) {
  const Vector24 preset = Table61Preset();
  for (const ArmPose& pose : SomePoses(5, 1, preset)) {
    std::unique_ptr<ceres::CostFunction> f(ArmPoeResidual::Create(
        Nominal(), pose, 0.08, 0.0008, ResidualPoint::kToolPoint));
    Vec6<double> r;
    Evaluate(*f, preset, &r);
    EXPECT_LT(r.norm(), 1e-9);
  }
}

TEST(ArmPoeResidual, BaseOriginIsTheThesisErrorTwist) {
  // kBaseOrigin with unit sigmas is Y = log(T^a T^-1)^V of (6.48); the tool
  // point referral is the same twist moved to P_a.
  const ArmGeometry<double> arm = Nominal();
  for (const ArmPose& pose : SomePoses(3, 2, Table61Preset())) {
    std::unique_ptr<ceres::CostFunction> base(ArmPoeResidual::Create(
        arm, pose, 1.0, 1.0, ResidualPoint::kBaseOrigin));
    std::unique_ptr<ceres::CostFunction> tip(
        ArmPoeResidual::Create(arm, pose, 1.0, 1.0, ResidualPoint::kToolPoint));
    Vec6<double> rb, rt;
    Evaluate(*base, Vector24::Zero(), &rb);
    Evaluate(*tip, Vector24::Zero(), &rt);
    const Vec6<double> y = PoseError(arm, pose);
    EXPECT_LT((rb - y).norm(), 1e-9 * y.norm());
    RigidTransform<double> to_point;
    to_point.p = -pose.measured.p;
    EXPECT_LT((rt - core::Adjoint(to_point) * y).norm(), 1e-9 * y.norm());
    // The rotation part is unchanged by the referral.
    EXPECT_LT((rt.tail<3>() - y.tail<3>()).norm(), 1e-12);
  }
}

TEST(ArmPoeResidual, ToolPointPartIsThePositionError) {
  // For small errors the v part referred to the tool point is P_a - P_c.
  const ArmGeometry<double> arm = Nominal();
  Vector24 small = Table61Preset() * 1e-3;
  for (const ArmPose& pose : SomePoses(3, 3, small)) {
    std::unique_ptr<ceres::CostFunction> f(
        ArmPoeResidual::Create(arm, pose, 1.0, 1.0, ResidualPoint::kToolPoint));
    Vec6<double> r;
    Evaluate(*f, Vector24::Zero(), &r);
    const Vec3<double> dp = pose.measured.p - ModelToolPose(arm, pose).p;
    EXPECT_LT((r.head<3>() - dp).norm(), 1e-3 * dp.norm());
  }
}

TEST(ArmPoeResidual, AutodiffJacobianMatchesFiniteDifferences) {
  const ArmGeometry<double> arm = Nominal();
  std::mt19937 rng(4);
  const Vector24 preset = Table61Preset();
  for (const ResidualPoint point :
       {ResidualPoint::kToolPoint, ResidualPoint::kBaseOrigin}) {
    for (const ArmPose& pose : SomePoses(3, 5, preset)) {
      std::unique_ptr<ceres::CostFunction> f(
          ArmPoeResidual::Create(arm, pose, 0.08, 0.0008, point));
      // At a point away from both zero and the solution.
      const Vector24 x = 0.5 * preset + testing::RandomErrors(1.0, 0.02, &rng);
      Vec6<double> r;
      const Eigen::Matrix<double, 6, 24> j = Evaluate(*f, x, &r);
      for (int k = 0; k < 24; ++k) {
        const double h = k % 6 < 3 ? 1e-5 : 1e-7;
        Vector24 xp = x, xm = x;
        xp(k) += h;
        xm(k) -= h;
        Vec6<double> rp, rm;
        Evaluate(*f, xp, &rp);
        Evaluate(*f, xm, &rm);
        const Vec6<double> fd = (rp - rm) / (2 * h);
        EXPECT_LT((j.col(k) - fd).norm(), 1e-6 * (1.0 + fd.norm()))
            << ArmPoeParameterName(k);
      }
    }
  }
}

TEST(ArmPoeModel, ErrorsRoundTrip) {
  const Vector24 preset = Table61Preset();
  const ArmGeometry<double> arm = Nominal();
  const Vector24 back = ErrorsBetween(arm, WithErrors(arm, preset));
  EXPECT_LT((back - preset).norm(), 1e-12);
}

TEST(ArmPoeModel, ParameterNames) {
  EXPECT_EQ(ArmPoeParameterName(0), "shoulder.x");
  EXPECT_EQ(ArmPoeParameterName(6 + 4), "elbow.ry");
  EXPECT_EQ(ArmPoeParameterName(12 + 1), "wrist.y");
  EXPECT_EQ(ArmPoeParameterName(23), "tool.rz");
}

}  // namespace
}  // namespace cdra::calibration
