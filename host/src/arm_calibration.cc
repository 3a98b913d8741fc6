// The arm's POE calibration (thesis §6.4): the Ceres solver of
// calibration/arm_poe_calibration.h and the thesis's iterative least squares
// (thesis_arm_calibration.h). Poses are joint readings (m x 7: shoulder phi,
// theta, sigma; elbow alpha; wrist phi, theta, sigma; rad) and measured 4x4
// tool poses T_OF in {O} (mm). Errors are the 24 error twists of X (6.49),
// (v, omega) per fixed transform (shoulder mount, elbow mount, wrist mount,
// tool), mm and rad.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "cdra/calibration/arm_poe_calibration.h"
#include "cdra/calibration/thesis_arm_calibration.h"
#include "convert.h"

namespace cdra::host {
namespace {

namespace cal = cdra::calibration;
using Deviation = std::pair<double, double>;  // dp (mm), dR (rad)

std::vector<cal::ArmPose> ToPoses(const MatX& joints,
                                  const std::vector<MatX>& measured,
                                  const char* what) {
  const std::string w(what);
  Require(joints.cols() == 7 || joints.rows() == 0,
          w + ": joints must be m x 7 (shoulder phi, theta, sigma; elbow "
              "alpha; wrist phi, theta, sigma)");
  Require(static_cast<size_t>(joints.rows()) == measured.size(),
          w + ": as many measured poses as joint rows");
  RequireFinite(joints, what);
  std::vector<cal::ArmPose> poses(measured.size());
  for (size_t k = 0; k < measured.size(); ++k) {
    const MatX& t = measured[k];
    Require(t.rows() == 4 && t.cols() == 4, w + ": poses must be 4x4");
    poses[k].q = joints.row(static_cast<Eigen::Index>(k)).transpose();
    poses[k].measured = {ToRotation(t.topLeftCorner(3, 3), what),
                         ToVec3(t.topRightCorner(3, 1), what)};
  }
  return poses;
}

cal::RobustLoss ToLoss(const std::string& loss) {
  if (loss == "none") return cal::RobustLoss::kNone;
  if (loss == "huber") return cal::RobustLoss::kHuber;
  Require(loss == "cauchy",
          "loss: expected 'none', 'huber' or 'cauchy', got '" + loss + "'");
  return cal::RobustLoss::kCauchy;
}

cal::ResidualPoint ToPoint(const std::string& point) {
  if (point == "tool_point") return cal::ResidualPoint::kToolPoint;
  Require(point == "base_origin",
          "point: expected 'tool_point' or 'base_origin', got '" + point + "'");
  return cal::ResidualPoint::kBaseOrigin;
}

std::vector<MatX> Mounts(const ArmGeometryD& arm) {
  std::vector<MatX> out;
  for (const auto& m : arm.mount) out.push_back(m.Matrix());
  return out;
}

Deviation Pair(const cal::Deviation& d) {
  return {d.position_mm, d.rotation_rad};
}

std::vector<std::string> Names(const std::vector<int>& indices) {
  std::vector<std::string> out;
  for (int k : indices) out.push_back(cal::ArmPoeParameterName(k));
  return out;
}

}  // namespace

void BindArmCalibration(nb::module_& m) {
  m.def(
      "arm_poe_parameter_names",
      [] {
        std::vector<std::string> out;
        for (int k = 0; k < cal::kArmPoeParameters; ++k) {
          out.push_back(cal::ArmPoeParameterName(k));
        }
        return out;
      },
      "The 24 error parameters of X (6.49): '<transform>.<x|y|z|rx|ry|rz>'.");

  nb::class_<cal::ArmPoeResult>(
      m, "ArmPoeResult",
      "The Ceres arm POE calibration (arm_poe_calibration.h).")
      .def_prop_ro(
          "mounts",
          [](const cal::ArmPoeResult& r) { return Mounts(r.calibrated); })
      .def_prop_ro("tool",
                   [](const cal::ArmPoeResult& r) {
                     return MatX(r.calibrated.tool.Matrix());
                   })
      .def_prop_ro("errors",
                   [](const cal::ArmPoeResult& r) { return VecX(r.errors); })
      .def_ro("covariance_ok", &cal::ArmPoeResult::covariance_ok)
      .def_prop_ro(
          "covariance",
          [](const cal::ArmPoeResult& r) { return MatX(r.covariance); })
      .def_prop_ro("sigma",
                   [](const cal::ArmPoeResult& r) { return VecX(r.sigma); })
      .def_prop_ro(
          "rank",
          [](const cal::ArmPoeResult& r) { return r.identifiability.rank; })
      .def_prop_ro("singular_values",
                   [](const cal::ArmPoeResult& r) {
                     return VecX(r.identifiability.singular_values);
                   })
      .def_prop_ro("unidentifiable",
                   [](const cal::ArmPoeResult& r) {
                     return r.identifiability.unidentifiable;
                   })
      .def_prop_ro("null_space",
                   [](const cal::ArmPoeResult& r) {
                     return MatX(r.identifiability.null_space);
                   })
      .def_prop_ro("held",
                   [](const cal::ArmPoeResult& r) { return Names(r.held); })
      .def_prop_ro("before",
                   [](const cal::ArmPoeResult& r) { return Pair(r.before); })
      .def_prop_ro("after",
                   [](const cal::ArmPoeResult& r) { return Pair(r.after); })
      .def_prop_ro(
          "verify_before",
          [](const cal::ArmPoeResult& r) { return Pair(r.verify_before); })
      .def_prop_ro(
          "verify_after",
          [](const cal::ArmPoeResult& r) { return Pair(r.verify_after); })
      .def_ro("chi2_per_dof", &cal::ArmPoeResult::chi2_per_dof)
      .def_ro("iterations", &cal::ArmPoeResult::iterations)
      .def_ro("converged", &cal::ArmPoeResult::converged)
      .def_ro("message", &cal::ArmPoeResult::message);

  m.def(
      "arm_poe_calibrate",
      [](const ArmGeometryD& arm, const MatX& joints,
         const std::vector<MatX>& measured, const MatX& verify_joints,
         const std::vector<MatX>& verify_measured, double position_sigma_mm,
         double rotation_sigma_rad, const std::string& loss, double loss_scale,
         bool hold_unidentifiable, const std::string& point, int max_iterations,
         bool compute_covariance) {
        Require(position_sigma_mm > 0.0 && rotation_sigma_rad > 0.0,
                "sigmas: must be positive");
        Require(loss_scale > 0.0, "loss_scale: must be positive");
        Require(max_iterations > 0, "max_iterations: must be positive");
        cal::ArmPoeOptions o;
        o.position_sigma_mm = position_sigma_mm;
        o.rotation_sigma_rad = rotation_sigma_rad;
        o.loss = ToLoss(loss);
        o.loss_scale = loss_scale;
        o.hold_unidentifiable = hold_unidentifiable;
        o.point = ToPoint(point);
        o.max_iterations = max_iterations;
        o.compute_covariance = compute_covariance;
        const std::vector<cal::ArmPose> poses =
            ToPoses(joints, measured, "poses");
        Require(poses.size() >= 4,
                "poses: at least 4 are needed (thesis 6.50), got " +
                    std::to_string(poses.size()));
        const std::vector<cal::ArmPose> verify =
            ToPoses(verify_joints, verify_measured, "verify");
        nb::gil_scoped_release release;
        return cal::ArmPoeCalibrate(arm, poses, verify, o);
      },
      nb::arg("arm"), nb::arg("joints"), nb::arg("measured"),
      nb::arg("verify_joints") = MatX(0, 7),
      nb::arg("verify_measured") = std::vector<MatX>(),
      nb::arg("position_sigma_mm") = 0.08,
      nb::arg("rotation_sigma_rad") = 0.0008, nb::arg("loss") = "none",
      nb::arg("loss_scale") = 3.0, nb::arg("hold_unidentifiable") = true,
      nb::arg("point") = "tool_point", nb::arg("max_iterations") = 100,
      nb::arg("compute_covariance") = true,
      "Calibrates the arm's four fixed transforms from measured tool poses "
      "(thesis §6.4, in Ceres); joints m x 7 (rad), measured 4x4 (mm).");

  nb::class_<cal::ThesisArmCalibrationResult>(
      m, "ThesisArmCalibrationResult",
      "The thesis's iterative least squares (thesis_arm_calibration.h).")
      .def_prop_ro("mounts",
                   [](const cal::ThesisArmCalibrationResult& r) {
                     return Mounts(r.calibrated);
                   })
      .def_prop_ro("tool",
                   [](const cal::ThesisArmCalibrationResult& r) {
                     return MatX(r.calibrated.tool.Matrix());
                   })
      .def_prop_ro("errors",
                   [](const cal::ThesisArmCalibrationResult& r) {
                     return VecX(r.errors);
                   })
      .def_ro("rank", &cal::ThesisArmCalibrationResult::rank)
      .def_prop_ro("singular_values",
                   [](const cal::ThesisArmCalibrationResult& r) {
                     return VecX(r.singular_values);
                   })
      .def_prop_ro("history",
                   [](const cal::ThesisArmCalibrationResult& r) {
                     std::vector<Deviation> out;
                     for (const auto& d : r.history) out.push_back(Pair(d));
                     return out;
                   })
      .def_ro("iterations", &cal::ThesisArmCalibrationResult::iterations)
      .def_ro("converged", &cal::ThesisArmCalibrationResult::converged);

  m.def(
      "arm_poe_thesis_calibrate",
      [](const ArmGeometryD& arm, const MatX& joints,
         const std::vector<MatX>& measured, int max_iterations,
         double tolerance) {
        const std::vector<cal::ArmPose> poses =
            ToPoses(joints, measured, "poses");
        Require(poses.size() >= 4,
                "poses: at least 4 are needed (thesis 6.50), got " +
                    std::to_string(poses.size()));
        cal::ThesisArmCalibrationOptions o;
        o.max_iterations = max_iterations;
        o.tolerance = tolerance;
        return cal::ThesisArmCalibrate(arm, poses, o);
      },
      nb::arg("arm"), nb::arg("joints"), nb::arg("measured"),
      nb::arg("max_iterations") = 20, nb::arg("tolerance") = 1e-10,
      "The thesis's iterative least squares (6.50-6.55), SVD pseudo-inverse.");
}

}  // namespace cdra::host
