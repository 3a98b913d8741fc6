// Tilt-&-Torsion angles (3.23) both ways, and every printed matrix of
// (3.31-3.34) and App. A against finite differences, in double and float.
#include "cdra/core/tilt_torsion.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/jet_support.h"
#include "cdra/core/module_joints.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

template <typename T>
class TiltTorsionTest : public ::testing::Test {
 protected:
  // Tolerance for exact identities, and for central finite differences with
  // step h (error h^2 plus rounding eps / h).
  static T Exact() { return std::is_same_v<T, float> ? T(2e-5) : T(1e-12); }
  static T Step() { return std::is_same_v<T, float> ? T(2e-3) : T(1e-5); }
  static T Fd() { return std::is_same_v<T, float> ? T(2e-3) : T(1e-8); }

  // phi, sigma uniform in (-pi, pi), theta in [lo, pi - lo].
  Vec3<T> RandomAngles(T lo = T(0.1)) {
    std::uniform_real_distribution<T> a(-Pi<T>(), Pi<T>()), t(lo, Pi<T>() - lo);
    return Vec3<T>(a(rng_), t(rng_), a(rng_));
  }
  Vec3<T> RandomVector() {
    std::uniform_real_distribution<T> u(T(-1), T(1));
    return Vec3<T>(u(rng_), u(rng_), u(rng_));
  }

  std::mt19937 rng_{7};
};

using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(TiltTorsionTest, Scalars);

template <typename T>
Mat3<T> CentralDifference(const Mat3<T>& plus, const Mat3<T>& minus, T h) {
  return (plus - minus) / (T(2) * h);
}

TYPED_TEST(TiltTorsionTest, RotationIsThePrintedMatrix) {
  using T = TypeParam;
  for (int k = 0; k < 20; ++k) {
    const Vec3<T> q = this->RandomAngles();
    const T cp = std::cos(q(0)), sp = std::sin(q(0));
    const T ct = std::cos(q(1)), st = std::sin(q(1));
    const T cd = std::cos(q(2) - q(0)), sd = std::sin(q(2) - q(0));
    Mat3<T> printed;  // (3.23) as printed
    printed << cp * ct * cd - sp * sd, -cp * ct * sd - sp * cd, cp * st,
        sp * ct * cd + cp * sd, -sp * ct * sd + cp * cd, sp * st,  //
        -st * cd, st * sd, ct;
    EXPECT_LT((TiltTorsionRotation(q) - printed).norm(), this->Exact());
  }
}

TYPED_TEST(TiltTorsionTest, AnglesInvertTheRotation) {
  using T = TypeParam;
  for (int k = 0; k < 200; ++k) {
    const Vec3<T> q = this->RandomAngles();
    const Vec3<T> back = TiltTorsionAngles<T>(TiltTorsionRotation(q));
    EXPECT_LT((back - q).norm(), T(20) * this->Exact()) << q.transpose();
  }
}

TYPED_TEST(TiltTorsionTest, AnglesAtAndNearThePoles) {
  using T = TypeParam;
  const T sigma = T(0.7);
  // theta = 0: R = Rz(sigma), phi = 0 by convention.
  Vec3<T> q = TiltTorsionAngles<T>(Rz<T>(sigma));
  EXPECT_EQ(q(0), T(0));
  EXPECT_EQ(q(1), T(0));
  EXPECT_NEAR(q(2), sigma, this->Exact());
  // theta = pi: only sigma - 2 phi is defined; phi = 0 and R is reproduced.
  const Mat3<T> flip = TiltTorsionRotation(Vec3<T>(T(0.4), Pi<T>(), sigma));
  q = TiltTorsionAngles(flip);
  EXPECT_EQ(q(0), T(0));
  EXPECT_NEAR(q(1), Pi<T>(), this->Exact());
  EXPECT_LT((TiltTorsionRotation(q) - flip).norm(), this->Exact());
  // Close to both poles the rotation is still reproduced to rounding.
  for (const T theta : {T(1e-9), T(1e-4), Pi<T>() - T(1e-4), T(3.14159)}) {
    for (int k = 0; k < 20; ++k) {
      Vec3<T> r = this->RandomAngles();
      r(1) = theta;
      const Mat3<T> R = TiltTorsionRotation(r);
      EXPECT_LT((TiltTorsionRotation<T>(TiltTorsionAngles(R)) - R).norm(),
                T(4) * this->Exact())
          << r.transpose();
    }
  }
}

// App. A (A.3): the columns of E are vect(dQ/dq_k Q^T).
TYPED_TEST(TiltTorsionTest, EIsTheAngularVelocityMap) {
  using T = TypeParam;
  const T h = this->Step();
  for (int k = 0; k < 20; ++k) {
    const Vec3<T> q = this->RandomAngles();
    const Mat3<T> R = TiltTorsionRotation(q);
    Mat3<T> fd;
    for (int j = 0; j < 3; ++j) {
      const Vec3<T> dq = Vec3<T>::Unit(j) * h;
      const Mat3<T> dR = CentralDifference<T>(
          TiltTorsionRotation<T>(q + dq), TiltTorsionRotation<T>(q - dq), h);
      fd.col(j) = Vect<T>(dR * R.transpose());
    }
    EXPECT_LT((TiltTorsionE(q) - fd).norm(), this->Fd()) << q.transpose();
  }
}

TYPED_TEST(TiltTorsionTest, SIsTheInverseOfE) {
  using T = TypeParam;
  for (int k = 0; k < 20; ++k) {
    const Vec3<T> q = this->RandomAngles();
    const Mat3<T> product = TiltTorsionS(q) * TiltTorsionE(q);
    EXPECT_LT((product - Mat3<T>::Identity()).norm(), T(50) * this->Exact());
  }
}

TYPED_TEST(TiltTorsionTest, PartialsMatchFiniteDifferences) {
  using T = TypeParam;
  const T h = this->Step();
  const Vec3<T> dphi = Vec3<T>::UnitX() * h, dtheta = Vec3<T>::UnitY() * h;
  for (int k = 0; k < 20; ++k) {
    const Vec3<T> q = this->RandomAngles(T(0.3));
    // Derivatives of S grow like 1/sin^3: compare relatively.
    const auto rel = [](const Mat3<T>& a, const Mat3<T>& b) {
      return (a - b).norm() / (T(1) + b.norm());
    };
    EXPECT_LT(rel(TiltTorsionEPhi(q),
                  CentralDifference<T>(TiltTorsionE<T>(q + dphi),
                                       TiltTorsionE<T>(q - dphi), h)),
              this->Fd());
    EXPECT_LT(rel(TiltTorsionETheta(q),
                  CentralDifference<T>(TiltTorsionE<T>(q + dtheta),
                                       TiltTorsionE<T>(q - dtheta), h)),
              this->Fd());
    EXPECT_LT(rel(TiltTorsionSPhi(q),
                  CentralDifference<T>(TiltTorsionS<T>(q + dphi),
                                       TiltTorsionS<T>(q - dphi), h)),
              T(10) * this->Fd());
    EXPECT_LT(rel(TiltTorsionSTheta(q),
                  CentralDifference<T>(TiltTorsionS<T>(q + dtheta),
                                       TiltTorsionS<T>(q - dtheta), h)),
              T(10) * this->Fd());
  }
}

// A smooth angle trajectory q(t) = q0 + q1 t + q2 t^2 / 2 at t = 0; omega(t)
// = E(q(t)) q_dot(t) (3.31), checked above.
template <typename T>
Vec3<T> OmegaAt(const Vec3<T>& q0, const Vec3<T>& q1, const Vec3<T>& q2, T t) {
  const Vec3<T> q = q0 + q1 * t + q2 * (t * t / T(2));
  return TiltTorsionE(q) * Vec3<T>(q1 + q2 * t);
}

TYPED_TEST(TiltTorsionTest, AccelerationMapsMatchFiniteDifferences) {
  using T = TypeParam;
  const T h = this->Step();
  for (int k = 0; k < 20; ++k) {
    const Vec3<T> q0 = this->RandomAngles(T(0.3));
    const Vec3<T> q1 = this->RandomVector(), q2 = this->RandomVector();
    const Vec3<T> omega = OmegaAt(q0, q1, q2, T(0));
    const Vec3<T> omega_dot =
        (OmegaAt(q0, q1, q2, h) - OmegaAt(q0, q1, q2, -h)) / (T(2) * h);
    // (3.33): omega_dot from the angles' rates.
    EXPECT_LT((TiltTorsionAngularAcceleration(q0, q1, q2) - omega_dot).norm(),
              this->Fd());
    // (3.34), corrected: the angles' second derivatives from omega_dot.
    const Vec3<T> q_ddot = TiltTorsionAngleAccelerations(q0, omega, omega_dot);
    EXPECT_LT((q_ddot - q2).norm(), T(20) * this->Fd());
  }
}

// The printed (3.34) takes phi_dot, theta_dot as rows of E_T&T times omega;
// with the rows of S_T&T (3.32) it is right, as printed it is not.
TEST(TiltTorsionErratum, PrintedEquation334UsesTheWrongRows) {
  const Vec3<double> q0(0.4, 1.1, -0.3), q1(0.5, -0.7, 0.2), q2(0.3, 0.1, -0.4);
  const double h = 1e-5;
  const Vec3<double> omega = OmegaAt(q0, q1, q2, 0.0);
  const Vec3<double> omega_dot =
      (OmegaAt(q0, q1, q2, h) - OmegaAt(q0, q1, q2, -h)) / (2 * h);
  const Mat3<double> e = TiltTorsionE(q0);
  const Mat3<double> s_dot_printed =
      TiltTorsionSPhi(q0) * e.row(0).dot(omega) +
      TiltTorsionSTheta(q0) * e.row(1).dot(omega);
  const Vec3<double> printed =
      s_dot_printed * omega + TiltTorsionS(q0) * omega_dot;
  EXPECT_GT((printed - q2).norm(), 1e-2);  // 0.06 here
  EXPECT_LT((TiltTorsionAngleAccelerations(q0, omega, omega_dot) - q2).norm(),
            1e-8);
}

// On Jets the inverse map differentiates too: d angles(R(q)) / dq = I.
TEST(TiltTorsionJet, AnglesOfRotationHaveUnitDerivative) {
  using J = ceres::Jet<double, 3>;
  const Vec3<J> q(J(0.4, 0), J(1.1, 1), J(-0.3, 2));
  const Vec3<J> back = TiltTorsionAngles<J>(TiltTorsionRotation(q));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back(i).a, q(i).a, 1e-14);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(back(i).v(j), i == j ? 1 : 0, 1e-12);
  }
}

// ModuleJoints inverts ModuleRotation for both kinds of module.
TYPED_TEST(TiltTorsionTest, ModuleJointsInvertModuleRotation) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (int k = 0; k < 50; ++k) {
    const Vec3<T> q = this->RandomAngles();
    const ModuleGeometry<T>& wrist = arm.module[kWrist];
    JointVector<T> qw(3);
    qw << q(0), q(1), q(2);
    const JointVector<T> back = ModuleJoints(wrist, ModuleRotation(wrist, qw));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(back(i), q(i), T(20) * this->Exact());
    const ModuleGeometry<T>& elbow = arm.module[kElbow];
    JointVector<T> qe(1);
    qe(0) = q(2);
    EXPECT_NEAR(ModuleJoints(elbow, ModuleRotation(elbow, qe))(0), q(2),
                T(20) * this->Exact());
  }
}

}  // namespace
}  // namespace cdra::core
