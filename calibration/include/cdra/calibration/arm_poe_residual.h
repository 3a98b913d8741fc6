// The arm's local-POE calibration model (thesis §6.4.1-§6.4.2): the four
// fixed transforms of the chain (6.42),
//   T_OF = T_OBs T_BsS(q_s) T_SBe T_BeE(alpha) T_EBw T_BwW(q_w) T_WF,
// i.e. in the core's terms (arm_geometry.h, 3.35) mount[shoulder],
// mount[elbow], mount[wrist] and tool, each carry an error twist dt that
// left-multiplies its nominal value, T = exp(dt^) T^n (6.43, 6.52-6.55). The
// module rotations come from the joint readings and are taken as exact (the
// modules are self-calibrated first, §6.4.2). A twist is (v, omega), mm and
// rad, expressed in the frame the transform maps into (the previous body:
// {O}, the shoulder platform, the elbow platform, the wrist platform).
//
// This header holds the data types shared by the thesis's iteration
// (thesis_arm_calibration.h) and the Ceres solver (arm_poe_calibration.h),
// the deviation metrics (6.61-6.62) and the Ceres cost functor: the error
// twist (6.48) of one measured tool pose, written over the core's templates
// so that Ceres differentiates it with Jets.
#ifndef CDRA_CALIBRATION_ARM_POE_RESIDUAL_H_
#define CDRA_CALIBRATION_ARM_POE_RESIDUAL_H_

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <cmath>
#include <string>
#include <vector>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/jet_support.h"
#include "cdra/core/lie.h"
#include "cdra/core/types.h"

namespace cdra::calibration {

using core::ArmGeometry;
using core::JointVector;
using core::Mat3;
using core::Mat6;
using core::RigidTransform;
using core::Vec3;
using core::Vec6;

// The four fixed transforms, in the order of X (6.49).
enum FixedTransform {
  kShoulderMount = 0,  // T_OBs = mount[shoulder]: {O} -> shoulder base
  kElbowMount = 1,     // T_SBe = mount[elbow]: shoulder platform -> elbow base
  kWristMount = 2,     // T_EBw = mount[wrist]: elbow platform -> wrist base
  kTool = 3,           // T_WF = tool: wrist platform -> {F}
  kFixedTransformCount = 4
};
inline constexpr int kArmPoeParameters = 6 * kFixedTransformCount;  // 24

// "shoulder", "elbow", "wrist", "tool": the names of the CLI's JSON.
inline const char* FixedTransformName(int i) {
  static const char* const kNames[kFixedTransformCount] = {"shoulder", "elbow",
                                                           "wrist", "tool"};
  return kNames[i];
}

// The name of parameter k of X: "<transform>.<x|y|z|rx|ry|rz>" (v then
// omega).
inline std::string ArmPoeParameterName(int k) {
  static const char* const kComponents[6] = {"x", "y", "z", "rx", "ry", "rz"};
  return std::string(FixedTransformName(k / 6)) + "." + kComponents[k % 6];
}

// The transform i of an arm.
template <typename T>
inline const RigidTransform<T>& Fixed(const ArmGeometry<T>& arm, int i) {
  return i == kTool ? arm.tool : arm.mount[i];
}
template <typename T>
inline RigidTransform<T>& Fixed(ArmGeometry<T>& arm, int i) {
  return i == kTool ? arm.tool : arm.mount[i];
}

// One calibration pose: the seven joint readings (the order of `cdra ik
// --json`: shoulder phi, theta, sigma; elbow alpha; wrist phi, theta, sigma;
// rad) and the measured tool pose T_OF^a in {O} (mm).
struct ArmPose {
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  RigidTransform<double> measured;
};

// The module rotations R_BsS, R_BeE, R_BwW of a pose (cable_kinematics.h,
// 3.11 and 3.23).
struct ModuleRotations {
  Mat3<double> r[core::kModuleCount];
};

inline ModuleRotations RotationsOf(const ArmGeometry<double>& arm,
                                   const Eigen::Matrix<double, 7, 1>& q) {
  ModuleRotations out;
  const int first[core::kModuleCount] = {0, 3, 4};
  for (int i = 0; i < core::kModuleCount; ++i) {
    const int n = arm.module[i].dof();
    JointVector<double> qi(n);
    for (int k = 0; k < n; ++k) qi(k) = q(first[i] + k);
    out.r[i] = core::ModuleRotation(arm.module[i], qi);
  }
  return out;
}

// The arm with error twists applied: T_i = exp(dt_i^) T_i^n (6.43, 6.52).
// errors: 24 values, the four twists of X (6.49) in order.
template <typename T>
inline ArmGeometry<T> WithErrors(const ArmGeometry<T>& nominal,
                                 const Eigen::Matrix<T, 24, 1>& errors) {
  ArmGeometry<T> arm = nominal;
  for (int i = 0; i < kFixedTransformCount; ++i) {
    const Vec6<T> dt = errors.template segment<6>(6 * i);
    Fixed(arm, i) = core::ExpSe3<T>(dt) * Fixed(nominal, i);
  }
  return arm;
}

// The identified errors (6.56-6.59): dt_i = log(T_i^c (T_i^n)^-1)^V.
inline Eigen::Matrix<double, 24, 1> ErrorsBetween(
    const ArmGeometry<double>& nominal, const ArmGeometry<double>& calibrated) {
  Eigen::Matrix<double, 24, 1> x;
  for (int i = 0; i < kFixedTransformCount; ++i) {
    x.segment<6>(6 * i) = core::LogSe3<double>(Fixed(calibrated, i) *
                                               Fixed(nominal, i).Inverse());
  }
  return x;
}

// The model's tool pose (6.60) at a pose's joint readings.
inline RigidTransform<double> ModelToolPose(const ArmGeometry<double>& arm,
                                            const ArmPose& pose) {
  const ModuleRotations r = RotationsOf(arm, pose.q);
  return core::ToolPose(arm, r.r[0], r.r[1], r.r[2]);
}

// The deviation metrics (6.61-6.62) of a model over poses: dp the rms of
// |P_a - P_c| (mm), dR the rms of |log(R_a^-1 R_c)| (rad).
struct Deviation {
  double position_mm = 0.0;
  double rotation_rad = 0.0;
};

inline Deviation DeviationOf(const ArmGeometry<double>& arm,
                             const std::vector<ArmPose>& poses) {
  Deviation d;
  if (poses.empty()) return d;
  for (const ArmPose& pose : poses) {
    const RigidTransform<double> c = ModelToolPose(arm, pose);
    d.position_mm += (pose.measured.p - c.p).squaredNorm();
    d.rotation_rad +=
        core::LogSo3<double>(pose.measured.R.transpose() * c.R).squaredNorm();
  }
  const double m = static_cast<double>(poses.size());
  d.position_mm = std::sqrt(d.position_mm / m);
  d.rotation_rad = std::sqrt(d.rotation_rad / m);
  return d;
}

// Where the error twist of a pose is referred.
enum class ResidualPoint {
  // The tool point P_a with {O}'s axes: Ad_{Trans(-P_a)} of the twist of
  // (6.48). Same se(3) element, so the same zero, but its v part is then,
  // to first order, the tool point's displacement P_a - P_c: what a
  // coordinate measuring machine's position noise perturbs. The default.
  kToolPoint,
  // {O}'s origin, exactly (6.48): v = P_a - dR P_c mixes the rotation error
  // with the tool point's lever arm |P_c| (~600 mm on the prototype), so a
  // rotation noise of sigma_R shows in v as ~|P_c| sigma_R.
  kBaseOrigin,
};

// The Ceres cost functor of one pose: the 6 residuals
//   r = W Ad log(T_OF^a T_OF(dt)^-1)^V                       (6.48)
// with T_OF(dt) the chain (6.43) through core::ToolPose, dt the four error
// twists (parameter blocks of 6: shoulder mount, elbow mount, wrist mount,
// tool), Ad the referral above and W = diag(1/sigma_p x3, 1/sigma_R x3), so
// that r is in units of the measurement's standard deviations.
class ArmPoeResidual {
 public:
  ArmPoeResidual(const ArmGeometry<double>& nominal, const ArmPose& pose,
                 double position_sigma_mm, double rotation_sigma_rad,
                 ResidualPoint point = ResidualPoint::kToolPoint)
      : nominal_(nominal),
        rotations_(RotationsOf(nominal, pose.q)),
        measured_(pose.measured),
        point_(point) {
    weight_ << Vec3<double>::Constant(1.0 / position_sigma_mm),
        Vec3<double>::Constant(1.0 / rotation_sigma_rad);
  }

  template <typename T>
  bool operator()(const T* shoulder, const T* elbow, const T* wrist,
                  const T* tool, T* residual) const {
    const T* blocks[kFixedTransformCount] = {shoulder, elbow, wrist, tool};
    ArmGeometry<T> arm;
    for (int i = 0; i < kFixedTransformCount; ++i) {
      const Vec6<T> dt = Eigen::Map<const Vec6<T>>(blocks[i]);
      Fixed(arm, i) =
          core::ExpSe3<T>(dt) * Fixed(nominal_, i).template Cast<T>();
    }
    const RigidTransform<T> model =
        core::ToolPose<T>(arm, rotations_.r[0].cast<T>(),
                          rotations_.r[1].cast<T>(), rotations_.r[2].cast<T>());
    const RigidTransform<T> measured = measured_.Cast<T>();
    Vec6<T> e = core::LogSe3<T>(measured * model.Inverse());
    if (point_ == ResidualPoint::kToolPoint) {
      RigidTransform<T> to_point;
      to_point.p = -measured.p;
      e = core::Adjoint<T>(to_point) * e;
    }
    Eigen::Map<Vec6<T>> r(residual);
    r = weight_.cast<T>().cwiseProduct(e);
    return true;
  }

  static ceres::CostFunction* Create(const ArmGeometry<double>& nominal,
                                     const ArmPose& pose,
                                     double position_sigma_mm,
                                     double rotation_sigma_rad,
                                     ResidualPoint point) {
    return new ceres::AutoDiffCostFunction<ArmPoeResidual, 6, 6, 6, 6, 6>(
        new ArmPoeResidual(nominal, pose, position_sigma_mm, rotation_sigma_rad,
                           point));
  }

 private:
  ArmGeometry<double> nominal_;
  ModuleRotations rotations_;
  RigidTransform<double> measured_;
  ResidualPoint point_;
  Vec6<double> weight_;
};

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_ARM_POE_RESIDUAL_H_
