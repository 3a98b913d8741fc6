// The arm's POE calibration in Ceres (thesis §6.4): the model of
// arm_poe_residual.h, one parameter block per fixed transform (its 6-vector
// error twist dt, left-multiplied on the nominal, T = exp(dt^) T^n as in
// 6.43 and 6.52-6.55), one residual block per measured tool pose (the
// weighted error twist of 6.48), solved by Levenberg-Marquardt.
//
// Gauge: 22 of the 24 parameters are identifiable (thesis_arm_calibration.h:
// a screw about/along the elbow's revolute axis moves freely between T_SBe
// and T_EBw). By default the wrist mount's error twist, which is expressed
// in the elbow platform frame, has its y translation and y rotation held at
// zero (a SubsetManifold): the whole elbow-axis screw is assigned to the
// elbow mount T_SBe. The tool poses the model predicts do not depend on
// this choice.
//
// Also: optional robust loss, the covariance of the parameters
// (ceres::Covariance, DENSE_SVD) and their one-sigma values, an
// identifiability report (singular values of the stacked weighted Jacobian,
// the unidentifiable directions named) and the deviation metrics
// (6.61-6.62) on the calibration poses and on held-out poses, before and
// after.
#ifndef CDRA_CALIBRATION_ARM_POE_CALIBRATION_H_
#define CDRA_CALIBRATION_ARM_POE_CALIBRATION_H_

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "cdra/calibration/arm_poe_residual.h"
#include "cdra/calibration/thesis_arm_calibration.h"
#include "cdra/core/lie.h"

namespace cdra::calibration {

using Matrix24 = Eigen::Matrix<double, kArmPoeParameters, kArmPoeParameters>;

enum class RobustLoss { kNone, kHuber, kCauchy };

struct ArmPoeOptions {
  // Measurement standard deviations: a FARO arm of 80 um (§6.4.5); the
  // rotation's from a calibration block of ~100 mm.
  double position_sigma_mm = 0.08;
  double rotation_sigma_rad = 0.08 / 100.0;
  ResidualPoint point = ResidualPoint::kToolPoint;
  // Hold the wrist mount's y translation and y rotation at 0 (the gauge
  // above). Without it the problem has a 2-D null space: LM still
  // converges to one of the equivalent solutions, and the covariance is
  // the pseudo-inverse one.
  bool hold_unidentifiable = true;
  RobustLoss loss = RobustLoss::kNone;
  // In whitened units: a pose whose 6 residuals (in sigmas) have a norm
  // above this is down-weighted.
  double loss_scale = 3.0;
  int max_iterations = 100;
  bool compute_covariance = true;
  // Singular values below this x the largest count as zero (the rank).
  double rank_threshold = 1e-9;
};

// The parameters held by the gauge, as indices into X (6.49).
inline std::vector<int> HeldParameters() {
  return {6 * kWristMount + 1, 6 * kWristMount + 4};  // wrist.y, wrist.ry
}

struct ArmPoeIdentifiability {
  int rank = 0;  // of the stacked weighted Jacobian, all 24 parameters free
  // Its singular values, largest first (parameters in mm and rad, residuals
  // in sigmas).
  Eigen::VectorXd singular_values;
  // One sentence per null direction: the two elbow-axis screws when the
  // null space holds them, then any other null direction by its largest
  // components (too few or degenerate poses).
  std::vector<std::string> unidentifiable;
  // An orthonormal basis of the null space, 24 x (24 - rank).
  Eigen::MatrixXd null_space;
};

namespace internal {

inline Eigen::Matrix<double, 6, 1> Weights(const ArmPoeOptions& o) {
  Eigen::Matrix<double, 6, 1> w;
  w << Vec3<double>::Constant(1.0 / o.position_sigma_mm),
      Vec3<double>::Constant(1.0 / o.rotation_sigma_rad);
  return w;
}

// The dominant components of a direction, e.g. "0.71 elbow.x - 0.71
// wrist.ry".
inline std::string DescribeDirection(const Vector24& n) {
  std::array<int, kArmPoeParameters> order;
  for (int k = 0; k < kArmPoeParameters; ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&n](int a, int b) { return std::abs(n(a)) > std::abs(n(b)); });
  std::string out;
  for (int j = 0; j < 3; ++j) {
    const double c = n(order[j]);
    if (std::abs(c) < 0.05) break;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.2f ", j == 0 ? "" : "+ ", c);
    out += buf + ArmPoeParameterName(order[j]) + " ";
  }
  if (!out.empty()) out.pop_back();
  return out;
}

}  // namespace internal

// The stacked Jacobian of the weighted residuals with respect to a left
// perturbation of each fixed transform at `arm`: W Ad D~ (6.50), with Ad the
// referral of ResidualPoint. Its rank and null space are those of the
// Ceres problem's Jacobian with no parameter held (the two differ by the
// invertible Jacobian of exp per block).
inline Eigen::MatrixXd WeightedJacobian(const ArmGeometry<double>& arm,
                                        const std::vector<ArmPose>& poses,
                                        const ArmPoeOptions& options) {
  const int m = static_cast<int>(poses.size());
  Eigen::MatrixXd j(6 * m, kArmPoeParameters);
  const Vec6<double> w = internal::Weights(options);
  for (int k = 0; k < m; ++k) {
    Matrix6x24 d = CalibrationJacobian(arm, poses[k]);
    if (options.point == ResidualPoint::kToolPoint) {
      RigidTransform<double> to_point;
      to_point.p = -poses[k].measured.p;
      d = core::Adjoint(to_point) * d;
    }
    j.middleRows<6>(6 * k) = w.asDiagonal() * d;
  }
  return j;
}

inline ArmPoeIdentifiability Identifiability(
    const ArmGeometry<double>& arm, const std::vector<ArmPose>& poses,
    const ArmPoeOptions& options = {}) {
  ArmPoeIdentifiability out;
  const Eigen::MatrixXd j = WeightedJacobian(arm, poses, options);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeFullV);
  svd.setThreshold(options.rank_threshold);
  out.singular_values = svd.singularValues();
  out.rank = static_cast<int>(svd.rank());
  const int nullity = kArmPoeParameters - out.rank;
  out.null_space = svd.matrixV().rightCols(nullity);
  if (nullity == 0) return out;
  // The named elbow-axis screws, if the null space holds them.
  const Eigen::Matrix<double, kArmPoeParameters, 2> named =
      ElbowAxisDirections(arm);
  const char* const kNames[2] = {
      "rotation about the elbow axis (y): elbow mount vs wrist mount",
      "translation along the elbow axis (y): elbow mount vs wrist mount"};
  Eigen::MatrixXd found(kArmPoeParameters, 0);
  for (int c = 0; c < 2; ++c) {
    const Vector24 n = named.col(c).normalized();
    const Vector24 outside =
        n - out.null_space * (out.null_space.transpose() * n);
    if (outside.norm() < 1e-6) {
      out.unidentifiable.push_back(kNames[c]);
      found.conservativeResize(Eigen::NoChange, found.cols() + 1);
      found.col(found.cols() - 1) = n;
    }
  }
  // The rest of the null space, orthogonal to the named directions.
  Eigen::MatrixXd rest = out.null_space;
  if (found.cols() > 0) {
    const Eigen::MatrixXd q =
        found.householderQr().householderQ() *
        Eigen::MatrixXd::Identity(kArmPoeParameters, found.cols());
    rest -= q * (q.transpose() * rest);
  }
  const int others = nullity - static_cast<int>(found.cols());
  if (others > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> r(rest, Eigen::ComputeThinU);
    for (int c = 0; c < others; ++c) {
      out.unidentifiable.push_back(
          "a direction with no effect on the tool "
          "poses: " +
          internal::DescribeDirection(r.matrixU().col(c)));
    }
  }
  return out;
}

struct ArmPoeResult {
  ArmGeometry<double> calibrated;  // T^c (6.60)
  Vector24 errors;  // dt (6.56-6.59), X's layout (6.49); held entries 0
  // Covariance of `errors` from the weighted Jacobian at the solution
  // (mm^2, mm rad, rad^2); valid only if covariance_ok.
  bool covariance_ok = false;
  Matrix24 covariance = Matrix24::Zero();
  Vector24 sigma = Vector24::Zero();      // sqrt(diag(covariance))
  ArmPoeIdentifiability identifiability;  // at the solution
  std::vector<int> held;                  // indices into X held at 0
  Deviation before;                       // calibration poses, nominal
  Deviation after;                        // calibration poses, calibrated
  Deviation verify_before;                // held-out poses, nominal
  Deviation verify_after;                 // held-out poses, calibrated
  // Sum of squared whitened residuals over its degrees of freedom (6m
  // minus the free parameters): ~1 when the sigmas are right.
  double chi2_per_dof = 0.0;
  int iterations = 0;
  bool converged = false;
  std::string message;  // Ceres's one-line report
};

// Calibrates `nominal` from `poses` (at least 4, 6.50); `verify` are
// held-out poses only evaluated.
inline ArmPoeResult ArmPoeCalibrate(const ArmGeometry<double>& nominal,
                                    const std::vector<ArmPose>& poses,
                                    const std::vector<ArmPose>& verify = {},
                                    const ArmPoeOptions& options = {}) {
  ArmPoeResult out;
  std::array<Vec6<double>, kFixedTransformCount> dt;
  for (Vec6<double>& b : dt) b.setZero();
  ceres::Problem problem;
  for (const ArmPose& pose : poses) {
    ceres::LossFunction* loss = nullptr;
    if (options.loss == RobustLoss::kHuber) {
      loss = new ceres::HuberLoss(options.loss_scale);
    } else if (options.loss == RobustLoss::kCauchy) {
      loss = new ceres::CauchyLoss(options.loss_scale);
    }
    problem.AddResidualBlock(
        ArmPoeResidual::Create(nominal, pose, options.position_sigma_mm,
                               options.rotation_sigma_rad, options.point),
        loss, dt[0].data(), dt[1].data(), dt[2].data(), dt[3].data());
  }
  if (options.hold_unidentifiable && !poses.empty()) {
    std::vector<int> held_in_block;
    for (int k : HeldParameters()) {
      out.held.push_back(k);
      held_in_block.push_back(k - 6 * kWristMount);
    }
    problem.SetManifold(dt[kWristMount].data(),
                        new ceres::SubsetManifold(6, held_in_block));
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-16;
  solver.gradient_tolerance = 1e-20;
  solver.parameter_tolerance = 1e-15;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  if (!poses.empty()) ceres::Solve(solver, &problem, &summary);
  out.message = summary.BriefReport();
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);

  for (int i = 0; i < kFixedTransformCount; ++i) {
    out.errors.segment<6>(6 * i) = dt[i];
  }
  out.calibrated = WithErrors(nominal, out.errors);
  const int free_parameters =
      kArmPoeParameters - static_cast<int>(out.held.size());
  const int dof = 6 * static_cast<int>(poses.size()) - free_parameters;
  out.chi2_per_dof = dof > 0 ? 2.0 * summary.final_cost / dof : 0.0;

  if (options.compute_covariance && !poses.empty()) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    if (!options.hold_unidentifiable) co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (int a = 0; a < kFixedTransformCount; ++a) {
      for (int b = a; b < kFixedTransformCount; ++b) {
        pairs.emplace_back(dt[a].data(), dt[b].data());
      }
    }
    out.covariance_ok = covariance.Compute(pairs, &problem);
    if (out.covariance_ok) {
      for (int a = 0; a < kFixedTransformCount; ++a) {
        for (int b = a; b < kFixedTransformCount; ++b) {
          Eigen::Matrix<double, 6, 6, Eigen::RowMajor> block;
          covariance.GetCovarianceBlock(dt[a].data(), dt[b].data(),
                                        block.data());
          out.covariance.block<6, 6>(6 * a, 6 * b) = block;
          out.covariance.block<6, 6>(6 * b, 6 * a) = block.transpose();
        }
      }
      out.sigma = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
    }
  }

  out.identifiability = Identifiability(out.calibrated, poses, options);
  out.before = DeviationOf(nominal, poses);
  out.after = DeviationOf(out.calibrated, poses);
  out.verify_before = DeviationOf(nominal, verify);
  out.verify_after = DeviationOf(out.calibrated, verify);
  return out;
}

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_ARM_POE_CALIBRATION_H_
