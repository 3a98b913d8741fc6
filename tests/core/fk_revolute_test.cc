// Closed-form FK of the 1-DOF module (3.14-3.18) and the candidate rule.
#include "cdra/core/fk_revolute.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cdra/core/module_fk.h"
#include "cdra/generated/prototype_arm.h"
#include "fk_test_support.h"
#include "thesis_examples.h"

namespace cdra::core {
namespace {

using testing_support::AddNoise;
using testing_support::Home;
using testing_support::OneDofExample;
using testing_support::PointError;
using testing_support::RandomFeasibleJoints;
using testing_support::RoundTripTol;

template <typename T>
class FkRevoluteTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FkRevoluteTest, Scalars);

ModuleGeometry<double> Elbow() {
  return generated::PrototypeArm<double>().module[kElbow];
}

TYPED_TEST(FkRevoluteTest, ElbowRoundTrips) {
  using T = TypeParam;
  const ModuleGeometry<double> gd = Elbow();
  const ModuleGeometry<T> g = gd.Cast<T>();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
    const Mat3<T> R = Ry<T>(T(q(0)));
    const CableVector<T> l = CableLengths(g, R);
    for (const ModuleFkResult<T>& fk :
         {SolveRevoluteFk(g, l), SolveModuleFk(g, l, Home<T>())}) {
      ASSERT_EQ(fk.status, FkStatus::kOk) << "alpha " << q(0);
      EXPECT_LT(PointError(g, fk.rotation, R), RoundTripTol<T>()) << q(0);
      EXPECT_LT(static_cast<double>(fk.residual), RoundTripTol<T>());
      EXPECT_TRUE(fk.tension_closed);
      EXPECT_GE(fk.candidates, 2);
      EXPECT_LE(fk.candidates, 4);
    }
  }
}

TYPED_TEST(FkRevoluteTest, EveryRootReproducesItsCableLength) {
  using T = TypeParam;
  const ModuleGeometry<T> g = Elbow().Cast<T>();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const CableVector<T> l = CableLengths(g, Ry<T>(T(u(rng))));
    for (int i = 0; i < 2; ++i) {
      T alpha[2];
      const int n = QuadraticAngles(CableQuadratic(g, i, l(i)), alpha);
      ASSERT_GE(n, 1);
      for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(static_cast<double>(CableLengths(g, Ry<T>(alpha[k]))(i)),
                    static_cast<double>(l(i)), 50 * RoundTripTol<T>());
      }
    }
  }
}

TYPED_TEST(FkRevoluteTest, OneDofExampleHomePose) {
  using T = TypeParam;
  const ModuleGeometry<T> g = OneDofExample<T>();
  const ModuleFkResult<T> fk = SolveRevoluteFk(g, CableLengths(g, Home<T>()));
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_LT(PointError(g, fk.rotation, Home<T>()), RoundTripTol<T>());
  EXPECT_TRUE(fk.tension_closed);
  // Pose II (90 deg, §4.3.5a) is found too, and reported not closed.
  const Mat3<T> R2 = Ry<T>(T(1.5707963267948966));
  const ModuleFkResult<T> fk2 = SolveRevoluteFk(g, CableLengths(g, R2));
  ASSERT_EQ(fk2.status, FkStatus::kOk);
  EXPECT_LT(PointError(g, fk2.rotation, R2), RoundTripTol<T>());
  EXPECT_FALSE(fk2.tension_closed);
}

// At alpha = pi the quadratic's leading coefficient a_i vanishes (3.17): the
// root t = infinity is alpha = pi and the other is the linear root -c/b.
TYPED_TEST(FkRevoluteTest, LinearCaseAtHalfTurn) {
  using T = TypeParam;
  const ModuleGeometry<T> g = Elbow().Cast<T>();
  const Mat3<T> R = Ry<T>(Pi<T>());
  const CableVector<T> l = CableLengths(g, R);
  const RevoluteQuadratic<T> q = CableQuadratic(g, 0, l(0));
  EXPECT_LT(std::abs(static_cast<double>(q.a)),
            100 * RoundTripTol<T>() * static_cast<double>(l(0)));
  T alpha[2];
  ASSERT_EQ(QuadraticAngles(q, alpha), 2);
  EXPECT_NEAR(std::abs(static_cast<double>(alpha[0])), M_PI, 1e-3);
  const double linear = 2 * std::atan(-static_cast<double>(q.c / q.b));
  EXPECT_NEAR(static_cast<double>(alpha[1]), linear, 1e-3);
  // Exactly a = 0 (built by hand) gives the same two roots without a
  // division by zero.
  const RevoluteQuadratic<T> exact{T(0), T(4), T(-2)};
  ASSERT_EQ(QuadraticAngles(exact, alpha), 2);
  EXPECT_NEAR(std::abs(static_cast<double>(alpha[0])), M_PI, 1e-6);
  EXPECT_NEAR(static_cast<double>(alpha[1]), 2 * std::atan(0.5), 1e-6);
  // The FK finds alpha = pi (outside the elbow's limits, but the lengths
  // admit no other pose).
  const ModuleFkResult<T> fk = SolveRevoluteFk(g, l);
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_LT(PointError(g, fk.rotation, R), 10 * RoundTripTol<T>());
}

TYPED_TEST(FkRevoluteTest, ImpossibleLengthsHaveNoSolution) {
  using T = TypeParam;
  const ModuleGeometry<T> g = Elbow().Cast<T>();
  CableVector<T> l(2);
  l << T(1000), T(1000);  // longer than |b| + |p|: negative discriminants
  EXPECT_EQ(SolveRevoluteFk(g, l).status, FkStatus::kNoSolution);
  EXPECT_EQ(SolveModuleFk(g, l, Home<T>()).status, FkStatus::kNoSolution);
  EXPECT_TRUE(std::isnan(static_cast<double>(SolveRevoluteFk(g, l).residual)));
  // One impossible cable: the other still gives candidates, and the
  // residual exposes the inconsistent sensor.
  const CableVector<T> good = CableLengths(g, Ry<T>(T(0.8)));
  l(0) = good(0);
  const ModuleFkResult<T> fk = SolveRevoluteFk(g, l);
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_GT(static_cast<double>(fk.residual), 500.0);
}

TYPED_TEST(FkRevoluteTest, BadInput) {
  using T = TypeParam;
  const ModuleGeometry<T> g = Elbow().Cast<T>();
  const CableVector<T> good = CableLengths(g, Ry<T>(T(0.5)));
  const T bad_values[] = {std::numeric_limits<T>::quiet_NaN(), T(0), T(-10),
                          std::numeric_limits<T>::infinity()};
  for (const T bad : bad_values) {
    CableVector<T> l = good;
    l(1) = bad;
    EXPECT_EQ(SolveRevoluteFk(g, l).status, FkStatus::kBadInput);
    EXPECT_EQ(SolveModuleFk(g, l, Home<T>()).status, FkStatus::kBadInput);
  }
  CableVector<T> three(3);
  three << good(0), good(1), good(1);
  EXPECT_EQ(SolveModuleFk(g, three, Home<T>()).status, FkStatus::kBadInput);
  // A spherical module is not the revolute closed form's business.
  const ModuleGeometry<T> shoulder =
      generated::PrototypeArm<T>().module[kShoulder];
  EXPECT_EQ(SolveRevoluteFk(shoulder, CableLengths(shoulder, Home<T>())).status,
            FkStatus::kBadInput);
}

TYPED_TEST(FkRevoluteTest, NoisyLengthsGiveResidualOfTheNoise) {
  using T = TypeParam;
  const ModuleGeometry<double> gd = Elbow();
  const ModuleGeometry<T> g = gd.Cast<T>();
  std::mt19937 rng(11);
  const double noise = 0.05;  // mm
  double worst = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointVector<double> q = RandomFeasibleJoints(gd, &rng);
    const Mat3<T> R = Ry<T>(T(q(0)));
    const CableVector<T> l = AddNoise(CableLengths(g, R), noise, &rng);
    const ModuleFkResult<T> fk = SolveRevoluteFk(g, l);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    // The pose fits one cable exactly, so the other cable's error is the
    // difference of two noises, amplified at most by the cables' leverage.
    EXPECT_LT(static_cast<double>(fk.residual), 10 * noise);
    EXPECT_LT(PointError(g, fk.rotation, R), 10 * noise);
    worst = std::max(worst, static_cast<double>(fk.residual));
  }
  EXPECT_GT(worst, noise / 10);  // the residual does see the noise
}

// The rule of fk_result.h on hand-made candidates.
TEST(FkCandidateRule, ResidualFirstThenLimitsThenClosure) {
  const Mat3<double> I = Mat3<double>::Identity();
  const FkCandidate<double> fit{I, 0.001, false, false};
  const FkCandidate<double> misfit{I, 5.0, true, true};
  EXPECT_TRUE(Preferable(fit, misfit, 1e-8));
  EXPECT_FALSE(Preferable(misfit, fit, 1e-8));
  // Tied residuals: within limits wins, then tension-closed.
  const FkCandidate<double> in_limits{I, 0.0, true, false};
  const FkCandidate<double> out_limits{I, 0.0, false, true};
  EXPECT_TRUE(Preferable(in_limits, out_limits, 1e-8));
  const FkCandidate<double> closed{I, 1e-10, true, true};
  const FkCandidate<double> open{I, 0.0, true, false};
  EXPECT_TRUE(Preferable(closed, open, 1e-8));
  EXPECT_FALSE(Preferable(open, closed, 1e-8));
}

// A module whose cables run along the joint's z-axis has l(alpha) =
// l(-alpha) for every cable: the lengths cannot tell +alpha from -alpha, and
// the joint limits decide.
TEST(FkRevoluteAmbiguity, LimitsDecideMirrorPoses) {
  ModuleGeometry<double> g;
  g.type = JointType::kRevolute;
  g.base.resize(3, 2);
  g.platform.resize(3, 2);
  g.base << 0, 0, 0, 0, -100, 120;
  g.platform << 0, 0, 0, 0, 50, -40;
  g.limits.lower(0) = 0;
  g.limits.upper(0) = M_PI;
  const Mat3<double> R = Ry(0.6);
  const ModuleFkResult<double> fk = SolveRevoluteFk(g, CableLengths(g, R));
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_LT(PointError(g, fk.rotation, R), 1e-9);
  g.limits.lower(0) = -M_PI;
  g.limits.upper(0) = 0;
  const ModuleFkResult<double> mirrored =
      SolveRevoluteFk(g, CableLengths(g, R));
  EXPECT_LT(PointError(g, mirrored.rotation, Mat3<double>(Ry(-0.6))), 1e-9);
}

}  // namespace
}  // namespace cdra::core
