// SE(3)/se(3) (§3.1.3): exp/log round trips (small angles and half turns
// included), the properties listed after (3.5) and (3.7), and the bracket
// (3.3) against the matrix commutator, in double and float.
#include "cdra/core/lie.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "cdra/core/jet_support.h"

namespace cdra::core {
namespace {

template <typename T>
class LieTest : public ::testing::Test {
 protected:
  static T Tol() { return std::is_same_v<T, float> ? T(2e-5) : T(1e-12); }

  Vec3<T> RandomVector(T scale) {
    std::uniform_real_distribution<T> u(-scale, scale);
    return Vec3<T>(u(rng_), u(rng_), u(rng_));
  }
  // A rotation vector of the given angle about a random axis.
  Vec3<T> RandomRotationVector(T angle) {
    return RandomVector(T(1)).normalized() * angle;
  }
  Vec6<T> RandomTwist(T angle) {
    Vec6<T> t;
    t << RandomVector(T(100)), RandomRotationVector(angle);
    return t;
  }
  RigidTransform<T> RandomTransform() {
    std::uniform_real_distribution<T> a(T(0), T(3));
    return ExpSe3(RandomTwist(a(rng_)));
  }

  std::mt19937 rng_{11};
};

using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(LieTest, Scalars);

template <typename T>
Mat4<T> Inverse(const Mat4<T>& m) {
  return RigidTransform<T>{m.template topLeftCorner<3, 3>(),
                           m.template topRightCorner<3, 1>()}
      .Inverse()
      .Matrix();
}

TYPED_TEST(LieTest, HatAndVeeAreInverse) {
  using T = TypeParam;
  const Vec6<T> t = this->RandomTwist(T(2));
  EXPECT_EQ(VeeSe3(HatSe3(t)), t);
  const Vec3<T> w = t.template tail<3>();
  EXPECT_EQ(VeeSo3(HatSo3(w)), w);
  const Vec3<T> x = this->RandomVector(T(1));
  EXPECT_LT((HatSo3(w) * x - w.cross(x)).norm(), this->Tol());
}

TYPED_TEST(LieTest, So3ExpLogRoundTrip) {
  using T = TypeParam;
  const T pi = Pi<T>();
  // From tiny angles through the small-angle branch to exact half turns.
  for (const T angle : {T(0), T(1e-9), T(1e-4), T(0.3), T(1.5), T(2.5),
                        pi - T(1e-3), pi - T(1e-6), pi}) {
    for (int k = 0; k < 10; ++k) {
      const Vec3<T> w = this->RandomRotationVector(angle);
      const Mat3<T> R = ExpSo3(w);
      EXPECT_LT((R.transpose() * R - Mat3<T>::Identity()).norm(), this->Tol());
      EXPECT_LT((ExpSo3<T>(LogSo3(R)) - R).norm(), T(4) * this->Tol());
      if (angle < pi - T(1e-3)) {  // at a half turn w and -w are both logs
        EXPECT_LT((LogSo3(R) - w).norm(), T(10) * this->Tol()) << angle;
      }
    }
  }
}

TYPED_TEST(LieTest, So3ExpIsRodriguesAngleAxis) {
  using T = TypeParam;
  const Vec3<T> k = this->RandomVector(T(1)).normalized();
  EXPECT_LT((ExpSo3<T>(k * T(0.8)) - AngleAxis<T>(k, T(0.8))).norm(),
            this->Tol());
}

TYPED_TEST(LieTest, Se3ExpLogRoundTrip) {
  using T = TypeParam;
  for (const T angle :
       {T(0), T(1e-8), T(1e-3), T(1), T(3), Pi<T>() - T(1e-4)}) {
    for (int k = 0; k < 10; ++k) {
      const Vec6<T> t = this->RandomTwist(angle);
      const RigidTransform<T> X = ExpSe3(t);
      const Vec6<T> back = LogSe3(X);
      EXPECT_LT((back - t).norm(), this->Tol() * (T(1) + t.norm())) << angle;
      const RigidTransform<T> again = ExpSe3(back);
      EXPECT_LT((again.Matrix() - X.Matrix()).norm(),
                this->Tol() * (T(1) + t.norm()));
    }
  }
}

// exp of a twist is the solution of X_dot = V^ X: compare with many small
// steps of the exact composition exp(V/n)^n.
TYPED_TEST(LieTest, Se3ExpIsTheGroupExponential) {
  using T = TypeParam;
  const Vec6<T> t = this->RandomTwist(T(1.2));
  RigidTransform<T> step = ExpSe3<T>(t / T(1024)), x;
  for (int i = 0; i < 10; ++i) step = step * step;  // exp(t / 1024)^1024
  x = ExpSe3(t);
  EXPECT_LT((x.Matrix() - step.Matrix()).norm(), T(2000) * this->Tol());
}

TYPED_TEST(LieTest, AdjointProperties) {
  using T = TypeParam;
  const T tol = T(50) * this->Tol() * T(100);  // entries reach ~100 mm
  for (int k = 0; k < 10; ++k) {
    const RigidTransform<T> X = this->RandomTransform(),
                            Y = this->RandomTransform();
    const Vec6<T> V = this->RandomTwist(T(1));
    EXPECT_LT((Adjoint(X) * Adjoint(Y) - Adjoint<T>(X * Y)).norm(), tol);
    EXPECT_LT((Adjoint(X).inverse() - Adjoint<T>(X.Inverse())).norm(), tol);
    // (Ad_X V)^ = X V^ X^-1 (§3.1.3).
    const Mat4<T> conj = X.Matrix() * HatSe3(V) * Inverse<T>(X.Matrix());
    EXPECT_LT((HatSe3<T>(Adjoint(X) * V) - conj).norm(), T(100) * tol);
  }
}

TYPED_TEST(LieTest, SmallAdjointAndBracket) {
  using T = TypeParam;
  const T tol = T(100) * this->Tol() * T(100);
  for (int k = 0; k < 10; ++k) {
    const Vec6<T> X = this->RandomTwist(T(1)), V = this->RandomTwist(T(1));
    EXPECT_LT((TwistAdjoint(X) * V + TwistAdjoint(V) * X).norm(), tol);
    EXPECT_LT((TwistAdjoint(X) * V - LieBracket(X, V)).norm(), tol);
    const Mat4<T> commutator = HatSe3(X) * HatSe3(V) - HatSe3(V) * HatSe3(X);
    EXPECT_LT((HatSe3(LieBracket(X, V)) - commutator).norm(), tol);
  }
}

// ad is the derivative of Ad: d/dt Ad_{exp(t X)} V at t = 0 is ad_X V.
TYPED_TEST(LieTest, SmallAdjointIsTheDerivativeOfAdjoint) {
  using T = TypeParam;
  const Vec6<T> X = this->RandomTwist(T(1)) / T(100),
                V = this->RandomTwist(T(1));
  const T h = std::is_same_v<T, float> ? T(1e-2) : T(1e-5);
  const Vec6<T> fd =
      (Adjoint<T>(ExpSe3<T>(X * h)) * V - Adjoint<T>(ExpSe3<T>(-X * h)) * V) /
      (T(2) * h);
  const Vec6<T> ad = TwistAdjoint(X) * V;
  EXPECT_LT((fd - ad).norm(), (std::is_same_v<T, float> ? T(2e-2) : T(1e-6)) *
                                  (T(1) + ad.norm()));
}

// On Jets the small-angle branch stays differentiable: d exp(t w)/dt at 0
// is w^.
TEST(LieJet, ExpDifferentiatesAtZero) {
  using J = ceres::Jet<double, 1>;
  const Vec3<double> w(0.3, -0.2, 0.5);
  const Vec3<J> wt(J(0, 0) * w.x(), J(0, 0) * w.y(), J(0, 0) * w.z());
  const Mat3<J> R = ExpSo3(wt);
  const Mat3<double> expected = Skew(w);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(R(i, j).v(0), expected(i, j), 1e-15);
  }
  const Vec3<J> back = LogSo3(R);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back(i).v(0), w(i), 1e-15);
}

}  // namespace
}  // namespace cdra::core
