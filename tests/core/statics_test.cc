// Statics of a module on the thesis' worked examples: §4.3.5(a) (1-DOF,
// two cables) and Table 4.1 (3-DOF, four cables), for the structure matrix
// (4.1), the tension-closure verdicts (§4.3.3), the induced dot products and
// the null-space approach (4.6-4.8).
#include <gtest/gtest.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/null_space.h"
#include "cdra/core/rotation.h"
#include "cdra/core/tension_closure.h"
#include "thesis_examples.h"

namespace cdra::core {
namespace {

using testing_support::FourCableExample;
using testing_support::OneDofExample;

template <typename T>
class StaticsTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(StaticsTest, Scalars);

template <typename T>
StructureMatrix<T> StructureAt(const ModuleGeometry<T>& g, const Mat3<T>& R) {
  return Structure(g, ComputeCables(g, R));
}

template <typename T>
T Deg(double d) {
  return T(d * 3.14159265358979323846 / 180.0);
}

// The thesis prints two decimals, sometimes truncated rather than rounded
// (-82.19 for -82.1995, -8.02 for -8.0150): 0.01 covers both.
constexpr double kPrinted = 0.01;

template <typename T, typename M>
void ExpectMatrixNear(const M& actual, std::initializer_list<double> rows,
                      double tol) {
  int i = 0;
  for (const double expected : rows) {
    const int r = i / static_cast<int>(actual.cols());
    const int c = i % static_cast<int>(actual.cols());
    EXPECT_NEAR(static_cast<double>(actual(r, c)), expected, tol)
        << "entry (" << r << ", " << c << ")";
    ++i;
  }
  EXPECT_EQ(i, actual.size());
}

TYPED_TEST(StaticsTest, OneDofExamplePoseI) {
  using T = TypeParam;
  const StructureMatrix<T> A = StructureAt(OneDofExample<T>(), Ry<T>(T(0)));
  ExpectMatrixNear<T>(A, {-82.19, 82.19}, kPrinted);
  EXPECT_TRUE(IsTensionClosed(A));
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.cols(), 1);
  ExpectMatrixNear<T>(N, {0.707, 0.707}, 5e-4);
}

TYPED_TEST(StaticsTest, OneDofExamplePoseII) {
  using T = TypeParam;
  const StructureMatrix<T> A =
      StructureAt(OneDofExample<T>(), Ry<T>(Deg<T>(90)));
  ExpectMatrixNear<T>(A, {-10.85, -44.72}, kPrinted);
  EXPECT_EQ(TensionClosure(A), ClosureVerdict::kSupportingHyperplane);
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.cols(), 1);
  ExpectMatrixNear<T>(N, {-0.972, 0.236}, 5e-4);
}

TYPED_TEST(StaticsTest, Table41PoseI) {
  using T = TypeParam;
  const StructureMatrix<T> A = StructureAt(FourCableExample<T>(), Ry<T>(T(0)));
  ExpectMatrixNear<T>(A,
                      {-20.48, -20.48, 20.48, 20.48,  //
                       36.87, -36.87, -36.87, 36.87,  //
                       8.19, -8.19, 8.19, -8.19},
                      kPrinted);
  // w_1..w_6 for (j, k) = (1,2), (1,3), (1,4), (2,3), (2,4), (3,4).
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  const double w[6][2] = {{24742, -24742}, {-24742, 24742}, {24742, -24742},
                          {24742, -24742}, {-24742, 24742}, {24742, -24742}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i + 1);
    ExpectMatrixNear<T>(InducedDots(A, pairs[i][0], pairs[i][1]),
                        {w[i][0], w[i][1]}, 1.0);
  }
  EXPECT_TRUE(IsTensionClosed(A));
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.cols(), 1);
  ExpectMatrixNear<T>(N, {0.5, 0.5, 0.5, 0.5}, 1e-4);
}

TYPED_TEST(StaticsTest, Table41PoseII) {
  using T = TypeParam;
  const StructureMatrix<T> A =
      StructureAt(FourCableExample<T>(), Ry<T>(Deg<T>(-90)));
  ExpectMatrixNear<T>(A,
                      {-8.02, 16.74, -16.74, 8.02,      //
                       -32.06, -66.98, -66.98, -32.06,  //
                       -20.04, -41.86, 41.86, 20.04},
                      kPrinted);
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  const double w[6][2] = {{89888, 43026},  {-89888, -43026}, {-43026, 43026},
                          {89888, -89888}, {43026, 89888},   {-43026, -89888}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i + 1);
    ExpectMatrixNear<T>(InducedDots(A, pairs[i][0], pairs[i][1]),
                        {w[i][0], w[i][1]}, 1.0);
  }
  EXPECT_EQ(TensionClosure(A), ClosureVerdict::kSupportingHyperplane);
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.cols(), 1);
  ExpectMatrixNear<T>(N, {0.6378, -0.3053, -0.3053, 0.6378}, 1e-4);
}

// A 3 x 6 structure matrix (prototype-like: six cables, three shared
// points) at an arbitrary pose.
template <typename T>
StructureMatrix<T> SixCableMatrix() {
  StructureMatrix<T> A(3, 6);
  A << T(-20.1), T(13.2), T(31.5), T(-7.7), T(-18.0), T(4.4),  //
      T(8.3), T(-29.9), T(12.6), T(22.1), T(-9.5), T(-3.3),    //
      T(15.2), T(6.1), T(-11.8), T(-25.4), T(9.9), T(2.7);
  return A;
}

TYPED_TEST(StaticsTest, PseudoInverseIsARightInverse) {
  using T = TypeParam;
  const StructureMatrix<T> A = SixCableMatrix<T>();
  const CableJacobian<T> P = PseudoInverse(A);
  ASSERT_EQ(P.rows(), 6);
  ASSERT_EQ(P.cols(), 3);
  const StructureMatrix<T> I3 = A * P;
  const double tol = sizeof(T) == 4 ? 1e-5 : 1e-12;
  EXPECT_LT(static_cast<double>((I3 - Mat3<T>::Identity()).norm()), tol);
  // A# = A^T (A A^T)^-1 is also the Moore-Penrose inverse: A# A symmetric.
  const Eigen::Matrix<T, 6, 6> PA = P * A;
  EXPECT_LT(static_cast<double>((PA - PA.transpose()).norm()), tol);
}

TYPED_TEST(StaticsTest, ParticularAndHomogeneousTensions) {
  using T = TypeParam;
  const StructureMatrix<T> A = SixCableMatrix<T>();
  const double tol = sizeof(T) == 4 ? 1e-4 : 1e-11;
  WrenchVector<T> W(3);
  W << T(100), T(-250), T(40);
  const CableVector<T> t = ParticularTension(A, W);
  // Fixed-size copies: GCC 12 misreads Eigen's packet loads on a 3-vector
  // with a dynamic size as out of bounds (-Warray-bounds).
  const Vec3<T> balance = A * t;
  const Vec3<T> wrench = W;
  EXPECT_LT(static_cast<double>((balance - wrench).norm() / wrench.norm()),
            tol);
  CableVector<T> Z(6);
  Z << T(1), T(2), T(-3), T(4), T(5), T(-6);
  const CableVector<T> h = HomogeneousTension(A, Z);
  EXPECT_LT(static_cast<double>((A * h).norm() / Z.norm()), tol);
  // (I - A# A) is a projector: applying it twice changes nothing.
  EXPECT_LT(static_cast<double>((HomogeneousTension(A, h) - h).norm()),
            tol * 10);
  // The particular solution has no null-space component (least norm).
  EXPECT_LT(static_cast<double>(std::abs(static_cast<double>(t.dot(h))) /
                                (t.norm() * h.norm())),
            tol * 10);
}

TYPED_TEST(StaticsTest, NullSpaceOfSixCablesHasThreeUnitVectors) {
  using T = TypeParam;
  const StructureMatrix<T> A = SixCableMatrix<T>();
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.rows(), 6);
  ASSERT_EQ(N.cols(), 3);
  const double tol = sizeof(T) == 4 ? 1e-4 : 1e-12;
  EXPECT_LT(static_cast<double>((A * N).norm()), tol * A.norm());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(static_cast<double>(N.col(k).norm()), 1.0, tol);
    // The RREF convention: free column 3 + k carries a nonzero free variable
    // and the other free columns are zero in this vector.
    for (int j = 0; j < 3; ++j) {
      if (j == k) {
        EXPECT_GT(static_cast<double>(N(3 + j, k)), 0.0);
      } else {
        EXPECT_EQ(static_cast<double>(N(3 + j, k)), 0.0);
      }
    }
  }
}

TYPED_TEST(StaticsTest, NullSpaceOfRankDeficientMatrix) {
  using T = TypeParam;
  // All four columns in the x-y plane: rank 2, so a two-dimensional kernel.
  StructureMatrix<T> A(3, 4);
  A << T(1), T(0), T(-1), T(1), T(0), T(1), T(0), T(-2), T(0), T(0), T(0), T(0);
  const NullSpaceBasis<T> N = NullSpace(A);
  ASSERT_EQ(N.cols(), 2);
  EXPECT_LT(static_cast<double>((A * N).norm()), 1e-6);
  // Free columns 3 and 4: (1, 0, 1, 0) / sqrt 2 and (-1, 2, 0, 1) / sqrt 6.
  ExpectMatrixNear<T>(
      N, {0.70711, -0.40825, 0.0, 0.81650, 0.70711, 0.0, 0.0, 0.40825}, 1e-5);
}

}  // namespace
}  // namespace cdra::core
