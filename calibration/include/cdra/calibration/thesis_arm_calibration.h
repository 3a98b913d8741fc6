// The thesis's own arm calibration (§6.4.2-§6.4.3), kept as the reference
// for the Ceres solver of arm_poe_calibration.h: the linear model Y = D X
// (6.48-6.49) stacked over m poses (6.50), solved by least squares (6.51)
// and iterated with the exponential update (6.52-6.55) until |X| < epsilon.
//
// The stacked D has rank 22, not 24, whatever the poses: the elbow is a
// revolute joint about y, and a screw xi about/along that axis commutes with
// Ry(alpha), so T_SBe exp(xi^) Ry(alpha) exp(-xi^) T_EBw = T_SBe Ry(alpha)
// T_EBw for every alpha. A rotation about and a translation along the elbow
// axis can move between T_SBe and T_EBw without changing any tool pose
// (ElbowAxisDirections below). (D^T D)^-1 of (6.51) therefore does not
// exist; the thesis's "pseudo-inverse of D" must in effect have been one
// that tolerates the rank deficiency. Here it is the SVD pseudo-inverse
// (singular values below a relative threshold dropped): the minimum-norm X
// of each step. Which of the equivalent solutions is reached depends on
// that choice and on the poses; the tool poses it predicts do not.
#ifndef CDRA_CALIBRATION_THESIS_ARM_CALIBRATION_H_
#define CDRA_CALIBRATION_THESIS_ARM_CALIBRATION_H_

#include <Eigen/Core>
#include <Eigen/SVD>
#include <vector>

#include "cdra/calibration/arm_poe_residual.h"
#include "cdra/core/arm_geometry.h"
#include "cdra/core/lie.h"

namespace cdra::calibration {

using Matrix6x24 = Eigen::Matrix<double, 6, kArmPoeParameters>;
using Vector24 = Eigen::Matrix<double, kArmPoeParameters, 1>;

// D = [I  Ad_{T_OS}  Ad_{T_OE}  Ad_{T_OW}] (6.49) at one pose, with T_OS,
// T_OE, T_OW the chain up to (not including) T_SBe, T_EBw, T_WF (6.45).
inline Matrix6x24 CalibrationJacobian(const ArmGeometry<double>& arm,
                                      const ArmPose& pose) {
  using X = RigidTransform<double>;
  const ModuleRotations r = RotationsOf(arm, pose.q);
  const X t_os = arm.mount[core::kShoulder] * X::Rotation(r.r[0]);
  const X t_oe = t_os * arm.mount[core::kElbow] * X::Rotation(r.r[1]);
  const X t_ow = t_oe * arm.mount[core::kWrist] * X::Rotation(r.r[2]);
  Matrix6x24 d;
  d.block<6, 6>(0, 0).setIdentity();
  d.block<6, 6>(0, 6) = core::Adjoint(t_os);
  d.block<6, 6>(0, 12) = core::Adjoint(t_oe);
  d.block<6, 6>(0, 18) = core::Adjoint(t_ow);
  return d;
}

// Y = log(T_OF^a T_OF^-1)^V (6.48-6.49) at one pose.
inline Vec6<double> PoseError(const ArmGeometry<double>& arm,
                              const ArmPose& pose) {
  return core::LogSe3<double>(pose.measured *
                              ModelToolPose(arm, pose).Inverse());
}

// D~ and Y~ of (6.50): 6m x 24 and 6m.
struct StackedModel {
  Eigen::MatrixXd d;
  Eigen::VectorXd y;
};

inline StackedModel Stack(const ArmGeometry<double>& arm,
                          const std::vector<ArmPose>& poses) {
  const int m = static_cast<int>(poses.size());
  StackedModel s{Eigen::MatrixXd(6 * m, kArmPoeParameters),
                 Eigen::VectorXd(6 * m)};
  for (int k = 0; k < m; ++k) {
    s.d.middleRows<6>(6 * k) = CalibrationJacobian(arm, poses[k]);
    s.y.segment<6>(6 * k) = PoseError(arm, poses[k]);
  }
  return s;
}

// The two directions of X that no tool pose sees (the null space of every
// D, exactly), at the transforms of `arm`: a screw xi in the elbow's base
// frame about (column 0: xi = (0, 0, 0, 0, 1, 0)) or along (column 1: xi =
// (0, 1, 0, 0, 0, 0)) its revolute y axis, added to T_SBe as
// T_SBe exp(xi^) = exp((Ad_{T_SBe} xi)^) T_SBe and taken from T_EBw as
// exp(-xi^) T_EBw. Unit xi (1 rad, 1 mm); columns not normalised.
inline Eigen::Matrix<double, kArmPoeParameters, 2> ElbowAxisDirections(
    const ArmGeometry<double>& arm) {
  Eigen::Matrix<double, kArmPoeParameters, 2> n =
      Eigen::Matrix<double, kArmPoeParameters, 2>::Zero();
  const Mat6<double> ad = core::Adjoint(arm.mount[core::kElbow]);
  for (int c = 0; c < 2; ++c) {
    Vec6<double> xi = Vec6<double>::Zero();
    xi(c == 0 ? 4 : 1) = 1.0;
    n.block<6, 1>(6 * kElbowMount, c) = ad * xi;
    n.block<6, 1>(6 * kWristMount, c) = -xi;
  }
  return n;
}

// The SVD pseudo-inverse solution of (6.51): singular values below
// relative_threshold x the largest count as zero (the rank).
struct LeastSquaresStep {
  Vector24 x;
  int rank = 0;
  Eigen::VectorXd singular_values;
};

inline LeastSquaresStep PseudoInverseSolve(const StackedModel& s,
                                           double relative_threshold) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      s.d, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(relative_threshold);
  LeastSquaresStep step;
  step.x = svd.solve(s.y);
  step.rank = static_cast<int>(svd.rank());
  step.singular_values = svd.singularValues();
  return step;
}

struct ThesisArmCalibrationOptions {
  int max_iterations = 20;
  double tolerance = 1e-10;           // epsilon on |X| (mixed mm and rad)
  double relative_threshold = 1e-10;  // of the pseudo-inverse
};

struct ThesisArmCalibrationResult {
  ArmGeometry<double> calibrated;   // T^c of (6.60)
  Vector24 errors;                  // dt of (6.56-6.59), vs the nominal
  int rank = 0;                     // of D~ at the nominal (first step)
  Eigen::VectorXd singular_values;  // of D~ at the nominal
  // dp, dR (6.61-6.62) on the calibration poses after k updates (k = 0:
  // the nominal model): the convergence of Fig. 6.14.
  std::vector<Deviation> history;
  int iterations = 0;  // updates applied
  bool converged = false;
};

// The iterative least squares of Fig. 6.13: X = D~^+ Y~, then
// T_ij <- exp(X_ij^) T_ij (6.52-6.55), until |X| < tolerance.
inline ThesisArmCalibrationResult ThesisArmCalibrate(
    const ArmGeometry<double>& nominal, const std::vector<ArmPose>& poses,
    const ThesisArmCalibrationOptions& options = {}) {
  ThesisArmCalibrationResult out;
  out.calibrated = nominal;
  out.history.push_back(DeviationOf(nominal, poses));
  for (int k = 0; k < options.max_iterations; ++k) {
    const LeastSquaresStep step = PseudoInverseSolve(
        Stack(out.calibrated, poses), options.relative_threshold);
    if (k == 0) {
      out.rank = step.rank;
      out.singular_values = step.singular_values;
    }
    for (int i = 0; i < kFixedTransformCount; ++i) {
      Fixed(out.calibrated, i) =
          core::ExpSe3<double>(step.x.segment<6>(6 * i)) *
          Fixed(out.calibrated, i);
    }
    ++out.iterations;
    out.history.push_back(DeviationOf(out.calibrated, poses));
    if (step.x.norm() < options.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.errors = ErrorsBetween(nominal, out.calibrated);
  return out;
}

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_THESIS_ARM_CALIBRATION_H_
