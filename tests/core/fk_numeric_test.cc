// Levenberg-Marquardt FK on SO(3) for any module (fk_numeric.h).
#include "cdra/core/fk_numeric.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cdra/core/fk_tetrahedron.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/rotation.h"
#include "cdra/generated/prototype_arm.h"
#include "fk_test_support.h"

namespace cdra::core {
namespace {

using testing_support::AddNoise;
using testing_support::Home;
using testing_support::IsRotation;
using testing_support::PointError;
using testing_support::RandomFeasibleJoints;
using testing_support::RoundTripTol;
using testing_support::SeparateSharedBases;

template <typename T>
class FkNumericTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FkNumericTest, Scalars);

// A rotation by `angle` about a random axis: the error of the initial guess
// (the previous pose of §3.1.1, a control period or more ago).
Mat3<double> RandomTurn(double angle, std::mt19937* rng) {
  std::normal_distribution<double> n;
  const Vec3<double> axis =
      Vec3<double>(n(*rng), n(*rng), n(*rng)).normalized();
  return AngleAxis<double>(axis, angle);
}

// A five-cable module with five distinct platform points: no tetrahedron
// plan, so SolveModuleFk takes the numeric path. The platform points are
// twisted alternately either way from their base points so that the
// cables' moments about z have both signs (tension-closed at home).
ModuleGeometry<double> FiveDistinctPoints() {
  ModuleGeometry<double> g;
  g.base.resize(3, 5);
  g.platform.resize(3, 5);
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * i / 5;
    const double twist = i % 2 == 0 ? 0.6 : -0.6;
    g.base.col(i) = Vec3<double>(110 * std::cos(a), 110 * std::sin(a), -70);
    g.platform.col(i) =
        Vec3<double>(45 * std::cos(a + twist), 45 * std::sin(a + twist), 50);
  }
  g.limits.lower = Vec3<double>(-M_PI, 0, -M_PI / 3);
  g.limits.upper = Vec3<double>(M_PI, M_PI / 3, M_PI / 3);
  return g;
}

// The modules of the round trips: shoulder, wrist, the 6-3 shoulder and the
// five-cable module.
ModuleGeometry<double> TestModule(int index) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  switch (index) {
    case 0:
      return arm.module[kShoulder];
    case 1:
      return arm.module[kWrist];
    case 2:
      return SeparateSharedBases(arm.module[kShoulder], 10.0);
    default:
      return FiveDistinctPoints();
  }
}
const char* const kModuleNames[] = {"shoulder", "wrist", "shoulder 6-3",
                                    "five distinct points"};

TYPED_TEST(FkNumericTest, RoundTripsFromANearbyGuess) {
  using T = TypeParam;
  for (int index = 0; index < 4; ++index) {
    SCOPED_TRACE(kModuleNames[index]);
    const ModuleGeometry<double> gd = TestModule(index);
    const ModuleGeometry<T> g = gd.Cast<T>();
    std::mt19937 rng(300 + index);
    int max_iterations = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
      const Mat3<double> Rd = ModuleRotation(gd, q);
      const Mat3<T> R = Rd.cast<T>();
      const Mat3<T> guess = Mat3<double>(RandomTurn(0.2, &rng) * Rd).cast<T>();
      const CableVector<T> l = CableLengths(g, R);
      const ModuleFkResult<T> fk = SolveNumericFk(g, l, guess);
      ASSERT_EQ(fk.status, FkStatus::kOk) << q.transpose();
      EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>())
          << q.transpose();
      EXPECT_LT(static_cast<double>(fk.residual), RoundTripTol<T>());
      EXPECT_TRUE(fk.tension_closed);
      EXPECT_TRUE(IsRotation(fk.rotation, sizeof(T) == 4 ? 1e-5 : 1e-12));
      max_iterations = std::max(max_iterations, fk.iterations);
    }
    EXPECT_LE(max_iterations, 20);
  }
}

TYPED_TEST(FkNumericTest, ModuleFkTakesTheNumericPathWithoutSharedPoints) {
  using T = TypeParam;
  const ModuleGeometry<double> gd = FiveDistinctPoints();
  ASSERT_FALSE(SupportsTetrahedronFk(gd));
  const ModuleGeometry<T> g = gd.Cast<T>();
  const Mat3<T> R = Mat3<double>(Rz(0.7) * Ry(0.5) * Rz(-0.4)).cast<T>();
  const ModuleFkResult<T> fk = SolveModuleFk(g, CableLengths(g, R), Home<T>());
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_GT(fk.iterations, 0);
  EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>());
}

TYPED_TEST(FkNumericTest, RevoluteModule) {
  using T = TypeParam;
  const ModuleGeometry<double> gd =
      generated::PrototypeArm<double>().module[kElbow];
  const ModuleGeometry<T> g = gd.Cast<T>();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
    const Mat3<T> R = Ry<T>(T(q(0)));
    // The guess may even carry a tilt the revolute joint cannot have.
    const Mat3<T> guess = Mat3<double>(Ry(q(0) + 0.05) * Rx(0.05)).cast<T>();
    const ModuleFkResult<T> fk = SolveNumericFk(g, CableLengths(g, R), guess);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>()) << q(0);
    EXPECT_EQ(static_cast<double>(fk.rotation(1, 1)), 1.0);
  }
}

// A local method can stop in a wrong local minimum when the guess is poor
// (here past the elbow's upper limit, beyond a cable's longest length); the
// residual, not the status, exposes it.
TYPED_TEST(FkNumericTest, WrongLocalMinimumShowsInTheResidual) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kElbow];
  const Mat3<T> R = Ry<T>(T(2.4));
  const ModuleFkResult<T> fk =
      SolveNumericFk(g, CableLengths(g, R), Mat3<T>(Ry<T>(T(2.6))));
  EXPECT_EQ(fk.status, FkStatus::kOk);
  EXPECT_GT(PointError(g, fk.rotation, R), 10.0);
  EXPECT_GT(static_cast<double>(fk.residual), 1.0);
  // The closed form has no such trap.
  const ModuleFkResult<T> closed =
      SolveModuleFk(g, CableLengths(g, R), Home<T>());
  EXPECT_LT(PointError(g, closed.rotation, R), RoundTripTol<T>());
}

// §3.1.1: along a trajectory the previous pose is a good guess, and a few
// iterations suffice.
TYPED_TEST(FkNumericTest, TracksATrajectory) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  Mat3<T> previous = Home<T>();
  for (int k = 0; k <= 200; ++k) {
    const double s = k / 200.0;
    JointVector<T> q(3);
    q << T(2.0 * s), T(1.8 * s), T(0.6 * std::sin(6 * s));
    const Mat3<T> R = ModuleRotation(g, q);
    const ModuleFkResult<T> fk =
        SolveNumericFk(g, CableLengths(g, R), previous);
    ASSERT_EQ(fk.status, FkStatus::kOk) << k;
    EXPECT_LE(fk.iterations, 6) << k;
    EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>()) << k;
    previous = fk.rotation;
  }
}

TYPED_TEST(FkNumericTest, NoisyLengthsAreFittedInLeastSquares) {
  using T = TypeParam;
  const ModuleGeometry<double> gd = TestModule(0);
  const ModuleGeometry<T> g = gd.Cast<T>();
  std::mt19937 rng(17);
  const double noise = 0.05;
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
    const Mat3<T> R = ModuleRotation(g, JointVector<T>(q.cast<T>()));
    const CableVector<T> l = AddNoise(CableLengths(g, R), noise, &rng);
    const ModuleFkResult<T> fk = SolveNumericFk(g, l, R);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    EXPECT_LT(static_cast<double>(fk.residual), 2 * noise);
    EXPECT_LT(PointError(g, fk.rotation, R), 10 * noise);
    // A least-squares fit: no worse in the sum of squares than the closed
    // form's pose.
    const ModuleFkResult<T> closed = SolveTetrahedronFk(g, l);
    ASSERT_EQ(closed.status, FkStatus::kOk);
    const double ls =
        static_cast<double>((CableLengths(g, fk.rotation) - l).squaredNorm());
    const double cf = static_cast<double>(
        (CableLengths(g, closed.rotation) - l).squaredNorm());
    EXPECT_LE(ls, cf * (1 + 1e-4) + 1e-9);
  }
}

TYPED_TEST(FkNumericTest, FlagsAndBadInput) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kWrist];
  const Mat3<T> R = Mat3<double>(Rz(0.5) * Ry(0.6) * Rz(0.1)).cast<T>();
  const CableVector<T> l = CableLengths(g, R);
  // One iteration from 0.5 rad away is not enough.
  const ModuleFkResult<T> short_run = SolveNumericFk(g, l, Home<T>(), 1);
  EXPECT_EQ(short_run.status, FkStatus::kNotConverged);
  EXPECT_EQ(short_run.iterations, 1);
  EXPECT_TRUE(std::isfinite(static_cast<double>(short_run.residual)));
  EXPECT_GT(static_cast<double>(short_run.residual), 1e-3);
  const ModuleFkResult<T> full = SolveNumericFk(g, l, Home<T>());
  EXPECT_EQ(full.status, FkStatus::kOk);
  EXPECT_LT(PointError(g, full.rotation, R), RoundTripTol<T>());
  Mat3<T> nan_guess = Home<T>();
  nan_guess(1, 2) = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(SolveNumericFk(g, l, nan_guess).status, FkStatus::kBadInput);
  CableVector<T> bad = l;
  bad(4) = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(SolveNumericFk(g, bad, Home<T>()).status, FkStatus::kBadInput);
  bad(4) = T(-3);
  EXPECT_EQ(SolveNumericFk(g, bad, Home<T>()).status, FkStatus::kBadInput);
  EXPECT_EQ(SolveNumericFk(g, CableVector<T>(l.head(4)), Home<T>()).status,
            FkStatus::kBadInput);
}

}  // namespace
}  // namespace cdra::core
