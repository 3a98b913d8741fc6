// Velocity and acceleration maps (§3.4.2-3.4.3, App. B) along smooth
// posture trajectories: module rates against finite differences of the cable
// lengths, the tool twist against finite differences of the forward chain,
// and the tool acceleration against finite differences of the tool twist,
// which also shows that the printed (B.9) (factor 2) is wrong. Reference
// values are computed in double; the maps under test run in double and float.
#include "cdra/core/arm_velocity.h"

#include <gtest/gtest.h>

#include <random>

#include "cdra/core/tilt_torsion.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

using ArmD = ArmGeometry<double>;

// Five-point central differences (error h^4) of f at 0.
template <typename F>
auto D1(const F& f, double h) -> decltype(f(0.0)) {
  using R = decltype(f(0.0));
  const R d = (f(-2 * h) - f(2 * h) + 8 * (f(h) - f(-h))) / (12 * h);
  return d;
}
template <typename F>
auto D2(const F& f, double h) -> decltype(f(0.0)) {
  using R = decltype(f(0.0));
  const R d = (16 * (f(h) + f(-h)) - (f(2 * h) + f(-2 * h)) - 30 * f(0.0)) /
              (12 * h * h);
  return d;
}

// Each module's joints quadratic in t: q(t) = q0 + q1 t + q2 t^2 / 2
// (index 0 only for the revolute elbow).
struct Trajectory {
  Vec3<double> q0[kModuleCount], q1[kModuleCount], q2[kModuleCount];

  Vec3<double> Joints(int i, double t) const {
    return q0[i] + q1[i] * t + q2[i] * (t * t / 2);
  }
  Vec3<double> Rates(int i, double t) const { return q1[i] + q2[i] * t; }

  Mat3<double> Rotation(int i, double t) const {
    const Vec3<double> q = Joints(i, t);
    return i == kElbow ? Ry(q(0)) : TiltTorsionRotation(q);
  }
  // Spatial angular velocity and acceleration (3.31, 3.33; verified in
  // tilt_torsion_test.cc); (0, alpha_dot, 0) for the elbow (§3.2.2).
  Vec3<double> Omega(int i, double t) const {
    if (i == kElbow) return Vec3<double>(0, Rates(i, t)(0), 0);
    return TiltTorsionE(Joints(i, t)) * Rates(i, t);
  }
  Vec3<double> OmegaDot(int i, double t) const {
    if (i == kElbow) return Vec3<double>(0, q2[i](0), 0);
    return TiltTorsionAngularAcceleration(Joints(i, t), Rates(i, t), q2[i]);
  }
  CableVector<double> Lengths(const ArmD& arm, int i, double t) const {
    return CableLengths<double>(arm.module[i], Rotation(i, t));
  }
  RigidTransform<double> Pose(const ArmD& arm, double t) const {
    return ToolPose<double>(arm, Rotation(kShoulder, t), Rotation(kElbow, t),
                            Rotation(kWrist, t));
  }
};

template <typename T>
class ArmVelocityTest : public ::testing::Test {
 protected:
  // Relative tolerance of a map against its double reference.
  static double Tol() { return std::is_same_v<T, float> ? 2e-4 : 1e-7; }

  Trajectory RandomTrajectory() {
    std::uniform_real_distribution<double> u(-1, 1), tilt(0.3, 1.2),
        bend(0.3, 2.0);
    Trajectory tr;
    for (int i = 0; i < kModuleCount; ++i) {
      tr.q0[i] = Vec3<double>(u(rng_), i == kElbow ? 0 : tilt(rng_), u(rng_));
      if (i == kElbow) tr.q0[i](0) = bend(rng_);
      tr.q1[i] = Vec3<double>(u(rng_), u(rng_), u(rng_));
      tr.q2[i] = Vec3<double>(u(rng_), u(rng_), u(rng_));
    }
    return tr;
  }
  // The prototype, and one with rotated mounts and tool.
  static ArmD Arm(bool rotated) {
    ArmD arm = generated::PrototypeArm<double>();
    if (rotated) {
      arm.mount[kShoulder].R =
          TiltTorsionRotation(Vec3<double>(0.3, 0.2, -0.1));
      arm.mount[kElbow].R = TiltTorsionRotation(Vec3<double>(-0.5, 0.15, 0.4));
      arm.mount[kElbow].p += Vec3<double>(12, -7, 0);
      arm.mount[kWrist].R = TiltTorsionRotation(Vec3<double>(1.0, 0.1, 0.2));
      arm.tool.R = TiltTorsionRotation(Vec3<double>(0.2, 0.3, 0.6));
      arm.tool.p = Vec3<double>(10, -20, 75);
    }
    return arm;
  }

  template <typename G, typename W>
  static double RelError(const G& got, const W& want) {
    const W got_d = got.template cast<double>();
    return (got_d - want).norm() / (1 + want.norm());
  }

  std::mt19937 rng_{44};
};

using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(ArmVelocityTest, Scalars);

// (3.20-3.22) and their inverses (B.3-B.7, B.12-B.16) for every module.
TYPED_TEST(ArmVelocityTest, ModuleMapsMatchCableLengthDerivatives) {
  using T = TypeParam;
  const ArmD arm = this->Arm(false);
  const ArmGeometry<T> arm_t = arm.Cast<T>();
  for (int k = 0; k < 10; ++k) {
    const Trajectory tr = this->RandomTrajectory();
    for (int i = 0; i < kModuleCount; ++i) {
      const auto lengths = [&](double t) { return tr.Lengths(arm, i, t); };
      const CableVector<double> l_dot = D1(lengths, 1e-3),
                                l_ddot = D2(lengths, 1e-3);
      const ModuleGeometry<T>& g = arm_t.module[i];
      const CableState<T> s = ComputeCables<T>(g, tr.Rotation(i, 0).cast<T>());
      const Vec3<T> omega = tr.Omega(i, 0).cast<T>(),
                    omega_dot = tr.OmegaDot(i, 0).cast<T>();
      EXPECT_LT(this->RelError(CableRates(g, s, omega), l_dot), this->Tol())
          << i;
      EXPECT_LT(
          this->RelError(CableAccelerations(g, s, omega, omega_dot), l_ddot),
          this->Tol())
          << i;
      const CableVector<T> l_dot_t = l_dot.cast<T>(),
                           l_ddot_t = l_ddot.cast<T>();
      EXPECT_LT(
          this->RelError(ModuleAngularVelocity(g, s, l_dot_t), tr.Omega(i, 0)),
          this->Tol())
          << i;
      EXPECT_LT(this->RelError(ModuleAngularAcceleration(g, s, omega, l_ddot_t),
                               tr.OmegaDot(i, 0)),
                this->Tol())
          << i;
    }
  }
}

// V_OF^s from the spooling rates (B.1) equals (T_dot T^-1)^v of the chain.
TYPED_TEST(ArmVelocityTest, ToolTwistMatchesForwardChain) {
  using T = TypeParam;
  for (const bool rotated : {false, true}) {
    const ArmD arm = this->Arm(rotated);
    const ArmGeometry<T> arm_t = arm.Cast<T>();
    for (int k = 0; k < 10; ++k) {
      const Trajectory tr = this->RandomTrajectory();
      const Mat4<double> pose_dot =
          D1([&](double t) { return tr.Pose(arm, t).Matrix(); }, 1e-3);
      const Vec6<double> expected =
          VeeSe3<double>(pose_dot * tr.Pose(arm, 0).Inverse().Matrix());
      Mat3<T> rotation[kModuleCount];
      CableVector<T> l_dot[kModuleCount];
      for (int i = 0; i < kModuleCount; ++i) {
        rotation[i] = tr.Rotation(i, 0).cast<T>();
        l_dot[i] = D1([&](double t) { return tr.Lengths(arm, i, t); }, 1e-3)
                       .template cast<T>();
      }
      EXPECT_LT(this->RelError(ToolTwist(arm_t, rotation, l_dot), expected),
                this->Tol())
          << rotated;
    }
  }
}

// The spooling rates and accelerations along a trajectory, from (3.20-3.22)
// (checked above against the lengths' derivatives).
struct CableMotion {
  Mat3<double> rotation[kModuleCount];
  CableVector<double> l_dot[kModuleCount], l_ddot[kModuleCount];
};
CableMotion MotionAt(const ArmD& arm, const Trajectory& tr, double t) {
  CableMotion m;
  for (int i = 0; i < kModuleCount; ++i) {
    m.rotation[i] = tr.Rotation(i, t);
    const CableState<double> s =
        ComputeCables<double>(arm.module[i], m.rotation[i]);
    m.l_dot[i] = CableRates<double>(arm.module[i], s, tr.Omega(i, t));
    m.l_ddot[i] = CableAccelerations<double>(arm.module[i], s, tr.Omega(i, t),
                                             tr.OmegaDot(i, t));
  }
  return m;
}

// (3.47, B.8) with the corrected (B.9): d/dt of the tool twist along a smooth
// cable trajectory.
TYPED_TEST(ArmVelocityTest, ToolAccelerationIsTheTwistsDerivative) {
  using T = TypeParam;
  for (const bool rotated : {false, true}) {
    const ArmD arm = this->Arm(rotated);
    const ArmGeometry<T> arm_t = arm.Cast<T>();
    for (int k = 0; k < 10; ++k) {
      const Trajectory tr = this->RandomTrajectory();
      const auto twist = [&](double t) {
        const CableMotion m = MotionAt(arm, tr, t);
        return ToolTwist<double>(arm, m.rotation, m.l_dot);
      };
      const Vec6<double> expected = D1(twist, 1e-3);
      const CableMotion m = MotionAt(arm, tr, 0);
      Mat3<T> rotation[kModuleCount];
      CableVector<T> l_dot[kModuleCount], l_ddot[kModuleCount];
      for (int i = 0; i < kModuleCount; ++i) {
        rotation[i] = m.rotation[i].cast<T>();
        l_dot[i] = m.l_dot[i].cast<T>();
        l_ddot[i] = m.l_ddot[i].cast<T>();
      }
      EXPECT_LT(this->RelError(ToolAcceleration(arm_t, rotation, l_dot, l_ddot),
                               expected),
                this->Tol())
          << rotated;
    }
  }
}

// The printed (B.9-B.10) double the ad terms: d/dt(Ad_G) V = 2 ad_{V_G} Ad_G V.
// That adds sum_i ad_{V_i} Ad_{G_i} (0, omega_i) once more, and disagrees
// with the finite differences.
TEST(ArmVelocityErratum, PrintedB9FactorTwoIsWrong) {
  const ArmD arm = generated::PrototypeArm<double>();
  Trajectory tr;
  for (int i = 0; i < kModuleCount; ++i) {
    tr.q0[i] = Vec3<double>(0.4, 0.7, -0.2);
    tr.q1[i] = Vec3<double>(0.6, -0.5, 0.3);
    tr.q2[i] = Vec3<double>(-0.2, 0.4, 0.1);
  }
  const auto twist = [&](double t) {
    const CableMotion m = MotionAt(arm, tr, t);
    return ToolTwist<double>(arm, m.rotation, m.l_dot);
  };
  const Vec6<double> expected = D1(twist, 1e-3);
  const CableMotion m = MotionAt(arm, tr, 0);
  const Vec6<double> ours =
      ToolAcceleration<double>(arm, m.rotation, m.l_dot, m.l_ddot);
  // The extra term of the printed version, from the chain's frames G_i.
  using X = RigidTransform<double>;
  const X g_s = arm.mount[kShoulder];
  const X g_e = g_s * X::Rotation(m.rotation[kShoulder]) * arm.mount[kElbow];
  const X g_w = g_e * X::Rotation(m.rotation[kElbow]) * arm.mount[kWrist];
  const auto term = [&](const X& g, int i) {
    Vec6<double> v;
    v << Vec3<double>::Zero(), tr.Omega(i, 0);
    return Vec6<double>(Adjoint(g) * v);
  };
  const Vec6<double> t_s = term(g_s, kShoulder), t_e = term(g_e, kElbow),
                     t_w = term(g_w, kWrist);
  const Vec6<double> printed = ours + TwistAdjoint(t_s) * t_e +
                               TwistAdjoint(Vec6<double>(t_s + t_e)) * t_w;
  EXPECT_LT((ours - expected).norm(), 1e-7 * (1 + expected.norm()));
  EXPECT_GT((printed - expected).norm(), 1e-2 * expected.norm());
}

}  // namespace
}  // namespace cdra::core
