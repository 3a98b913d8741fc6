// The thesis's simulation of the arm calibration (§6.4.4), shared by the
// arm_*_test.cc suites: random poses within the joint limits and tension
// closed, preset errors applied as T^a = exp(t^) T to the four fixed
// transforms, the "measured" tool poses of the actual arm, and optional
// Gaussian measurement noise.
#ifndef CDRA_TESTS_CALIBRATION_ARM_TEST_SUPPORT_H_
#define CDRA_TESTS_CALIBRATION_ARM_TEST_SUPPORT_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "cdra/calibration/arm_poe_residual.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/lie.h"
#include "cdra/core/tension_closure.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::calibration::testing {

using Vector24 = Eigen::Matrix<double, 24, 1>;

// Table 6.1, preset errors dt' (mm, rad), in X's order (6.49): T_OBs,
// T_SBe, T_EBw, T_WF.
inline Vector24 Table61Preset() {
  Vector24 x;
  x << -6.5597, 3.8277, 8.9030, 0.1207, 0.1538, -0.0910,  // T_OBs
      2.0158, 6.4144, 6.0300, -0.1290, 0.0207, -0.0010,   // T_SBe
      4.8284, 4.6296, 3.9088, 0.1285, -0.1471, 0.0130,    // T_EBw
      6.1681, 3.6960, 5.2650, 0.1712, -0.0511, -0.0579;   // T_WF
  return x;
}

// Table 6.1, identified errors (the thesis's own poses, not ours).
inline Vector24 Table61Identified() {
  Vector24 x;
  x << -6.5597, 3.8277, 8.9030, 0.1207, 0.1538, -0.0910,  // T_OBs
      1.5354, 6.1907, 6.0510, -0.1290, 0.0223, -0.0011,   // T_SBe
      4.8264, 4.8539, 3.8983, 0.1285, -0.1487, 0.0131,    // T_EBw
      6.1681, 3.6960, 5.2650, 0.1712, -0.0511, -0.0579;   // T_WF
  return x;
}

// The thesis's nominal model: the prototype, whose fixed transforms are the
// pure translations of §6.4.4 step 3 (p_os, p_se, p_ew, p_wf).
inline ArmGeometry<double> Nominal() {
  return generated::PrototypeArm<double>();
}

inline bool ModuleClosed(const core::ModuleGeometry<double>& g,
                         const Mat3<double>& r) {
  return core::IsTensionClosed(core::Structure(g, core::ComputeCables(g, r)));
}

// m random joint readings within the joint limits, each module tension
// closed (§6.4.4 step 1).
inline std::vector<Eigen::Matrix<double, 7, 1>> RandomJoints(
    const ArmGeometry<double>& arm, int m, std::mt19937* rng) {
  std::vector<Eigen::Matrix<double, 7, 1>> out;
  const int first[3] = {0, 3, 4};
  while (static_cast<int>(out.size()) < m) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 3; ++i) {
      const core::ModuleGeometry<double>& g = arm.module[i];
      for (int k = 0; k < g.dof(); ++k) {
        std::uniform_real_distribution<double> u(g.limits.lower(k),
                                                 g.limits.upper(k));
        q(first[i] + k) = u(*rng);
      }
    }
    const ModuleRotations r = RotationsOf(arm, q);
    bool closed = true;
    for (int i = 0; i < 3; ++i)
      closed = closed && ModuleClosed(arm.module[i], r.r[i]);
    if (closed) out.push_back(q);
  }
  return out;
}

// The "measured" poses of the actual arm T^a = exp(t'^) T (§6.4.4 step 3).
inline std::vector<ArmPose> Simulate(
    const ArmGeometry<double>& nominal, const Vector24& preset,
    const std::vector<Eigen::Matrix<double, 7, 1>>& joints) {
  const ArmGeometry<double> actual = WithErrors(nominal, preset);
  std::vector<ArmPose> out;
  for (const auto& q : joints) {
    ArmPose p;
    p.q = q;
    p.measured = ModelToolPose(actual, p);
    out.push_back(p);
  }
  return out;
}

// Gaussian noise: sigma_p (mm) per axis on the position, a rotation vector
// of sigma_r (rad) per axis left-multiplied on the rotation.
inline std::vector<ArmPose> AddNoise(std::vector<ArmPose> poses, double sigma_p,
                                     double sigma_r, std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (ArmPose& p : poses) {
    Vec3<double> dp, dw;
    for (int k = 0; k < 3; ++k) dp(k) = sigma_p * n(*rng);
    for (int k = 0; k < 3; ++k) dw(k) = sigma_r * n(*rng);
    p.measured.p += dp;
    p.measured.R = core::ExpSo3<double>(dw) * p.measured.R;
  }
  return poses;
}

// Uniform errors of +-dv (mm) and +-dw (rad), as in §6.4.4.
inline Vector24 RandomErrors(double dv, double dw, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector24 x;
  for (int k = 0; k < 24; ++k) x(k) = (k % 6 < 3 ? dv : dw) * u(*rng);
  return x;
}

// The screw xi (elbow base frame) with T^c_SBe = T^a_SBe exp(xi^): for a
// solution equivalent to the actual arm, a pure screw about/along y.
inline Vec6<double> ElbowScrew(const ArmGeometry<double>& actual,
                               const ArmGeometry<double>& calibrated) {
  return core::LogSe3<double>(actual.mount[core::kElbow].Inverse() *
                              calibrated.mount[core::kElbow]);
}

}  // namespace cdra::calibration::testing

#endif  // CDRA_TESTS_CALIBRATION_ARM_TEST_SUPPORT_H_
