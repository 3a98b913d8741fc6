// Tetrahedron FK (3.24-3.30) of the 3-3 prototype modules and the built 6-3
// variant (§6.3.1b).
#include "cdra/core/fk_tetrahedron.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cdra/core/jet_support.h"
#include "cdra/core/module_fk.h"
#include "cdra/generated/prototype_arm.h"
#include "fk_test_support.h"
#include "thesis_examples.h"

namespace cdra::core {
namespace {

using testing_support::AddNoise;
using testing_support::FourCableExample;
using testing_support::Home;
using testing_support::IsRotation;
using testing_support::PointError;
using testing_support::RandomFeasibleJoints;
using testing_support::RoundTripTol;
using testing_support::SeparateSharedBases;

template <typename T>
class FkTetrahedronTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FkTetrahedronTest, Scalars);

// The spherical modules under test: shoulder and wrist as built in the
// thesis (3-3) and with their shared base points split 10 mm apart (6-3).
ModuleGeometry<double> SphericalModule(int index) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ModuleGeometry<double> g = arm.module[index < 2 ? kShoulder : kWrist];
  return index % 2 == 0 ? g : SeparateSharedBases(g, 10.0);
}
const char* const kModuleNames[] = {"shoulder 3-3", "shoulder 6-3", "wrist 3-3",
                                    "wrist 6-3"};

TEST(SupportsTetrahedronFk, DetectsSharedPlatformPoints) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(SupportsTetrahedronFk(SphericalModule(i))) << kModuleNames[i];
  }
  EXPECT_TRUE(SupportsTetrahedronFk(FourCableExample<double>()));
  EXPECT_FALSE(SupportsTetrahedronFk(arm.module[kElbow]));
  // Shared points found to within rounding (points read from a file).
  ModuleGeometry<double> g = arm.module[kShoulder];
  g.platform(0, 5) += 1e-12;
  EXPECT_TRUE(SupportsTetrahedronFk(g));
  // 2 mm apart: no longer shared.
  ModuleGeometry<double> apart = arm.module[kShoulder];
  for (int i = 0; i < 6; i += 2) apart.platform(2, i) += 2.0;
  EXPECT_FALSE(SupportsTetrahedronFk(apart));
  // Only one shared point left: no pair to build R from (3.30).
  ModuleGeometry<double> one = arm.module[kShoulder];
  one.platform(2, 2) += 2.0;
  one.platform(2, 4) += 2.0;
  EXPECT_FALSE(SupportsTetrahedronFk(one));
  // A shared point whose two base points are in line with O cannot be
  // trilaterated (a circle of apexes).
  ModuleGeometry<double> four = FourCableExample<double>();
  four.base.col(3) = 2.0 * four.base.col(0);
  EXPECT_FALSE(SupportsTetrahedronFk(four));
}

TYPED_TEST(FkTetrahedronTest, TrilaterationApexesFitAllThreeEdges) {
  using T = TypeParam;
  const Vec3<T> ba(T(0), T(129), T(-72));
  const Vec3<T> bb(T(111.7), T(-64.5), T(-72));
  const Vec3<T> p(T(30.2), T(-12.0), T(58.4));
  Vec3<T> apex[2];
  ASSERT_EQ(
      Trilaterate<T>(ba, bb, p.norm(), (p - ba).norm(), (p - bb).norm(), apex),
      2);
  const double tol = sizeof(T) == 4 ? 1e-4 : 1e-11;
  for (const Vec3<T>& a : apex) {
    EXPECT_NEAR(static_cast<double>(a.norm()), static_cast<double>(p.norm()),
                tol * 100);
    EXPECT_NEAR(static_cast<double>((a - ba).norm()),
                static_cast<double>((p - ba).norm()), tol * 100);
    EXPECT_NEAR(static_cast<double>((a - bb).norm()),
                static_cast<double>((p - bb).norm()), tol * 100);
  }
  // One of the two is p itself; the other its mirror image.
  const double d = std::min(static_cast<double>((apex[0] - p).norm()),
                            static_cast<double>((apex[1] - p).norm()));
  EXPECT_LT(d, tol * 100);
  // Edges violating the triangle inequality: no apex.
  EXPECT_EQ(Trilaterate<T>(ba, bb, p.norm(), T(1), (p - bb).norm(), apex), 0);
}

TYPED_TEST(FkTetrahedronTest, RoundTripsOnRandomFeasiblePoses) {
  using T = TypeParam;
  for (int index = 0; index < 4; ++index) {
    SCOPED_TRACE(kModuleNames[index]);
    const ModuleGeometry<double> gd = SphericalModule(index);
    const ModuleGeometry<T> g = gd.Cast<T>();
    std::mt19937 rng(100 + index);
    for (int trial = 0; trial < 500; ++trial) {
      const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
      const Mat3<T> R = ModuleRotation(g, JointVector<T>(q.cast<T>()));
      const CableVector<T> l = CableLengths(g, R);
      for (const ModuleFkResult<T>& fk :
           {SolveTetrahedronFk(g, l), SolveModuleFk(g, l, Home<T>())}) {
        ASSERT_EQ(fk.status, FkStatus::kOk);
        EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>())
            << q.transpose();
        EXPECT_LT(static_cast<double>(fk.residual), RoundTripTol<T>());
        EXPECT_TRUE(fk.tension_closed);
        EXPECT_GE(fk.candidates, 1);
        EXPECT_LE(fk.candidates, 12);  // three pairs of points, four each
      }
    }
  }
}

TYPED_TEST(FkTetrahedronTest,
           NoisyLengthsGiveProperRotationAndResidualOfTheNoise) {
  using T = TypeParam;
  const double noise = 0.05;  // mm
  for (int index = 0; index < 4; ++index) {
    SCOPED_TRACE(kModuleNames[index]);
    const ModuleGeometry<double> gd = SphericalModule(index);
    const ModuleGeometry<T> g = gd.Cast<T>();
    std::mt19937 rng(200 + index);
    double worst = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
      const Mat3<T> R = ModuleRotation(g, JointVector<T>(q.cast<T>()));
      const CableVector<T> l = AddNoise(CableLengths(g, R), noise, &rng);
      const ModuleFkResult<T> fk = SolveTetrahedronFk(g, l);
      ASSERT_EQ(fk.status, FkStatus::kOk);
      EXPECT_TRUE(IsRotation(fk.rotation, sizeof(T) == 4 ? 1e-5 : 1e-12));
      EXPECT_LT(static_cast<double>(fk.residual), 20 * noise) << q.transpose();
      EXPECT_LT(PointError(g, fk.rotation, R), 20 * noise) << q.transpose();
      worst = std::max(worst, static_cast<double>(fk.residual));
    }
    EXPECT_GT(worst, noise / 10);
  }
}

// Table 4.1's module has no cable beyond the four the closed form uses, so
// all four candidates fit those lengths; the residual of the mirrored ones
// comes only from (3.30) forcing an inconsistent pair of points onto a
// rotation, and the true pose wins.
TEST(FkTetrahedron, FourCableExampleHomePose) {
  const ModuleGeometry<double> g = FourCableExample<double>();
  const Mat3<double> I = Mat3<double>::Identity();
  const ModuleFkResult<double> fk = SolveTetrahedronFk(g, CableLengths(g, I));
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_EQ(fk.candidates, 4);
  EXPECT_LT(PointError(g, fk.rotation, I), 1e-9);
  EXPECT_TRUE(fk.tension_closed);
}

TYPED_TEST(FkTetrahedronTest, InconsistentAndBadInput) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  const CableVector<T> good =
      CableLengths(g, Mat3<T>(Ry<T>(T(0.4)) * Rz<T>(T(0.2))));
  // Cables 1 and 6 share p1: 5 mm leaves no tetrahedron with this edge,
  // but p2 and p3 still give a pose, and the residual exposes the cable.
  CableVector<T> l = good;
  l(0) = T(5);
  const ModuleFkResult<T> one_bad = SolveTetrahedronFk(g, l);
  ASSERT_EQ(one_bad.status, FkStatus::kOk);
  EXPECT_GT(static_cast<double>(one_bad.residual), 50.0);
  // Cable 2 too (p2 with cable 3): only one point left, no rotation.
  l(1) = T(5);
  EXPECT_EQ(SolveTetrahedronFk(g, l).status, FkStatus::kNoSolution);
  EXPECT_EQ(SolveModuleFk(g, l, Home<T>()).status, FkStatus::kNoSolution);
  // One cable 3 mm off: still a pose. Candidates from the points that
  // cable does not reach fit the others exactly, so the residual is at most
  // 3 mm; no rotation fits all six, so it stays of that order.
  l = good;
  l(2) += T(3);
  const ModuleFkResult<T> off = SolveModuleFk(g, l, Home<T>());
  ASSERT_EQ(off.status, FkStatus::kOk);
  EXPECT_LE(static_cast<double>(off.residual), 3.0 + 1e-3);
  EXPECT_GT(static_cast<double>(off.residual), 1.0);
  const T bad_values[] = {std::numeric_limits<T>::quiet_NaN(), T(0), T(-1)};
  for (const T bad : bad_values) {
    l = good;
    l(3) = bad;
    EXPECT_EQ(SolveTetrahedronFk(g, l).status, FkStatus::kBadInput);
    EXPECT_EQ(SolveModuleFk(g, l, Home<T>()).status, FkStatus::kBadInput);
  }
  CableVector<T> five = good.head(5);
  EXPECT_EQ(SolveModuleFk(g, five, Home<T>()).status, FkStatus::kBadInput);
}

// The closed form is differentiable: with Jets, dR/dl matches central
// differences (what a calibration of §6.3 would use). Table 4.1's module
// has a single pair of points, so the chosen candidate cannot switch
// between the differences' two sides.
TEST(FkTetrahedronJet, DerivativeMatchesFiniteDifferences) {
  using J = ceres::Jet<double, 1>;
  const ModuleGeometry<double> gd = FourCableExample<double>();
  const ModuleGeometry<J> gj = gd.Cast<J>();
  const Mat3<double> R = Rz(0.3) * Ry(0.4) * Rz(-0.5);
  const CableVector<double> l = CableLengths(gd, R);
  for (int k = 0; k < 4; ++k) {
    CableVector<J> lj = l.cast<J>();
    lj(k).v[0] = 1.0;
    const ModuleFkResult<J> fk = SolveTetrahedronFk(gj, lj);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    const double h = 1e-6;
    CableVector<double> lp = l, lm = l;
    lp(k) += h;
    lm(k) -= h;
    const Mat3<double> fd = (SolveTetrahedronFk(gd, lp).rotation -
                             SolveTetrahedronFk(gd, lm).rotation) /
                            (2 * h);
    EXPECT_GT(fd.norm(), 1e-3);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(fk.rotation(i).v[0], fd(i), 1e-6) << "cable " << k;
    }
  }
}

}  // namespace
}  // namespace cdra::core
