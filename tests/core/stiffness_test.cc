// Stiffness K = k' A L^-1 A^T (4.12-4.14) and the Stiffness Condition Index
// (§4.6.2).
#include "cdra/core/stiffness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cdra/core/rotation.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

template <typename T>
class StiffnessTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(StiffnessTest, Scalars);

template <typename T>
double Tol() {
  return sizeof(T) == 4 ? 2e-5 : 1e-12;
}

// K as the sum of the cables' springs, k'/l_i a_i a_i^T (4.10-4.12),
// written out independently of the matrix product in stiffness.h.
template <typename T>
Eigen::MatrixXd SpringSum(const StructureMatrix<T>& A, const CableVector<T>& l,
                          double k_prime) {
  const Eigen::MatrixXd a = A.template cast<double>();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(a.rows(), a.rows());
  for (int i = 0; i < a.cols(); ++i) {
    K += k_prime / static_cast<double>(l(i)) * a.col(i) * a.col(i).transpose();
  }
  return K;
}

TYPED_TEST(StiffnessTest, ShoulderStiffnessIsTheSumOfCableSprings) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  const CableState<T> s =
      ComputeCables(g, Mat3<T>(Rz<T>(T(0.4)) * Ry<T>(T(0.7)) * Rz<T>(T(-0.2))));
  const T k_prime = T(2500);  // N (k_i = k'/l_i in N/mm)
  const StiffnessMatrix<T> K = Stiffness(g, s, k_prime);
  ASSERT_EQ(K.rows(), 3);
  const Eigen::MatrixXd expected =
      SpringSum(Structure(g, s), s.length, static_cast<double>(k_prime));
  EXPECT_LT((K.template cast<double>() - expected).norm() / expected.norm(),
            Tol<T>());
  EXPECT_LT(static_cast<double>((K - K.transpose()).norm()),
            Tol<T>() * expected.norm());
}

TYPED_TEST(StiffnessTest, ElbowStiffnessIsOneByOne) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kElbow];
  const CableState<T> s = ComputeCables(g, Ry<T>(T(1.1)));
  const StiffnessMatrix<T> K = Stiffness(g, s, T(1000));
  ASSERT_EQ(K.rows(), 1);
  ASSERT_EQ(K.cols(), 1);
  const StructureMatrix<T> A = Structure(g, s);
  const double expected =
      1000.0 * (static_cast<double>(A(0, 0) * A(0, 0) / s.length(0)) +
                static_cast<double>(A(0, 1) * A(0, 1) / s.length(1)));
  EXPECT_NEAR(static_cast<double>(K(0, 0)), expected, Tol<T>() * expected);
  EXPECT_EQ(StiffnessConditionIndex(K), 1);
  StiffnessMatrix<T> zero = StiffnessMatrix<T>::Zero(1, 1);
  EXPECT_EQ(StiffnessConditionIndex(zero), 0);
}

TYPED_TEST(StiffnessTest, SciOfKnownSpectra) {
  using T = TypeParam;
  // Six cables along +-x, +-y, +-z of equal length: K = 2 k'/l I, SCI = 1.
  StructureMatrix<T> A(3, 6);
  A << T(1), T(-1), T(0), T(0), T(0), T(0),  //
      T(0), T(0), T(1), T(-1), T(0), T(0),   //
      T(0), T(0), T(0), T(0), T(1), T(-1);
  CableVector<T> l = CableVector<T>::Constant(6, T(100));
  EXPECT_NEAR(StiffnessConditionIndex(Stiffness(A, l, T(50))), 1.0, Tol<T>());
  // Column scales 1, 2, 4 give eigenvalues in the ratio 1 : 4 : 16.
  A.row(1) *= T(2);
  A.row(2) *= T(4);
  const StiffnessMatrix<T> K = Stiffness(A, l, T(50));
  EXPECT_NEAR(StiffnessConditionIndex(K), 1.0 / 16.0, Tol<T>());
  // SCI is invariant under a rotation of the base frame: K -> Q K Q^T.
  const Mat3<T> Q = Rz<T>(T(0.3)) * Ry<T>(T(-1.2)) * Rz<T>(T(2.0));
  const StiffnessMatrix<T> rotated = Q * K * Q.transpose();
  EXPECT_NEAR(StiffnessConditionIndex(rotated), 1.0 / 16.0, 10 * Tol<T>());
  // Coplanar cables: K is singular, SCI = 0.
  A.row(2).setZero();
  EXPECT_NEAR(StiffnessConditionIndex(Stiffness(A, l, T(50))), 0.0, Tol<T>());
}

TYPED_TEST(StiffnessTest, SciIsIndependentOfKPrimeAndMatchesDouble) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kWrist];
  const CableState<T> s =
      ComputeCables(g, Mat3<T>(Ry<T>(T(0.5)) * Rz<T>(T(0.3))));
  const auto sci = StiffnessConditionIndex(Stiffness(g, s, T(1)));
  EXPECT_GT(sci, 0);
  EXPECT_LT(sci, 1);
  EXPECT_NEAR(StiffnessConditionIndex(Stiffness(g, s, T(3000))), sci, 1e-5);
  const ModuleGeometry<double> gd =
      generated::PrototypeArm<double>().module[kWrist];
  const CableState<double> sd =
      ComputeCables(gd, Mat3<double>(Ry<double>(0.5) * Rz<double>(0.3)));
  EXPECT_NEAR(StiffnessConditionIndex(Stiffness(gd, sd, 1.0)), sci, 1e-5);
}

}  // namespace
}  // namespace cdra::core
