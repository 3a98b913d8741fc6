// Manipulability (3.42) against the product of J's singular values, for the
// spherical and the revolute module, in double and float.
#include "cdra/core/manipulability.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "cdra/core/tilt_torsion.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

template <typename T>
class ManipulabilityTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(ManipulabilityTest, Scalars);

// sqrt(det(J^T J)) is the product of J's singular values.
template <typename T>
T SingularValueProduct(const CableJacobian<T>& J) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> Jd =
      J.template cast<double>();
  const Eigen::VectorXd sv =
      Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();
  return static_cast<T>(sv.prod());
}

TYPED_TEST(ManipulabilityTest, IsTheProductOfSingularValues) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-12);
  for (const int module : {kShoulder, kWrist}) {
    const ModuleGeometry<T>& g = arm.module[module];
    for (const T theta : {T(0), T(0.4), T(1.2)}) {
      const Mat3<T> R = TiltTorsionRotation(Vec3<T>(T(0.3), theta, T(-0.5)));
      const T m = Manipulability(g, R);
      const T expected =
          SingularValueProduct<T>(Jacobian(g, ComputeCables(g, R)));
      EXPECT_GT(m, T(1000));  // mm^3: three singular values of ~10-100 mm
      EXPECT_NEAR(m / expected, T(1), tol) << module << " " << theta;
    }
  }
  const ModuleGeometry<T>& elbow = arm.module[kElbow];
  const CableState<T> s = ComputeCables<T>(elbow, Ry<T>(T(0.7)));
  EXPECT_NEAR(Manipulability(elbow, s), Jacobian(elbow, s).norm(),
              tol * T(100));
}

// At the home pose the shoulder's m_J follows from the geometry by hand:
// cable i's row is (b_i x p_i) / l_i.
TEST(Manipulability, HomePoseByHand) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ModuleGeometry<double>& g = arm.module[kShoulder];
  Mat3<double> jtj = Mat3<double>::Zero();
  for (int i = 0; i < g.cables(); ++i) {
    const Vec3<double> b = g.base.col(i), p = g.platform.col(i);
    const Vec3<double> row = b.cross(p) / (p - b).norm();
    jtj += row * row.transpose();
  }
  EXPECT_NEAR(Manipulability<double>(g, Mat3<double>::Identity()),
              std::sqrt(jtj.determinant()), 1e-6);
}

}  // namespace
}  // namespace cdra::core
