// The known moments of gravity and payload (gravity.h): hand-computed poses,
// the virtual-work check against the potential energy's gradient (by
// ceres::Jet), and equilibrium A t = D (4.1) with the optimiser's tensions.
#include "cdra/core/gravity.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cdra/core/jet_support.h"
#include "cdra/core/tension_distribution.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

constexpr double kG = 9.80665;
constexpr double kHalfPi = 1.5707963267948966;

ArmJoints<double> Joints(const Vec3<double>& s, double alpha,
                         const Vec3<double>& w) {
  ArmJoints<double> q;
  q.shoulder = s;
  q.elbow = alpha;
  q.wrist = w;
  return q;
}

TEST(Gravity, GeneratedArmCarriesTheMasses) {
  // §5.2.5: about 1 kg in all; the prototype stands, gravity -z in {O}.
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  double total = 0.0;
  for (const LinkMass<double>& l : arm.link) total += l.kg;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(arm.gravity, Vec3<double>(0, 0, -kG));
  EXPECT_EQ(arm.link[kShoulder].com, Vec3<double>(0, 0, 170));
}

TEST(Gravity, HomePoseStandsOnItsJoints) {
  // Every mass straight above its joints: no moment anywhere, any payload.
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const GravityMoments<double> m = KnownMoments(arm, ArmJoints<double>(), 5.0);
  for (int k = 0; k < kModuleCount; ++k) {
    EXPECT_EQ(m.d[k].size(), arm.module[k].dof());
    EXPECT_LT(m.d[k].norm(), 1e-9) << k;
  }
}

TEST(Gravity, ShoulderTiltedFlatByHand) {
  // theta = 90 deg, phi = 0: R_OS = Ry(90), the whole arm lies along +x of
  // {O}. A mass m at lever x (mm) under g = -z gives the moment (0, m g x, 0)
  // about the joint; the cables must exert its opposite. Levers from S: upper
  // arm 170, forearm 300 + 110, hand 500 + 50, tool 575; from E: 110, 250,
  // 275; from W: 50, 75. Payload 1 kg.
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const GravityMoments<double> m =
      KnownMoments(arm, Joints({0, kHalfPi, 0}, 0.0, {0, 0, 0}), 1.0);
  const double s = 0.45 * 170 + 0.35 * 410 + 0.2 * 550 + 1.0 * 575;  // 905
  EXPECT_NEAR(m.d[kShoulder](0), 0.0, 1e-9);
  EXPECT_NEAR(m.d[kShoulder](1), -s * kG, 1e-9);
  EXPECT_NEAR(m.d[kShoulder](2), 0.0, 1e-9);
  // The elbow's base frame is the shoulder's platform (y unchanged): gravity
  // pulls the forearm towards +alpha, so the cables pull it back.
  ASSERT_EQ(m.d[kElbow].size(), 1);
  EXPECT_NEAR(m.d[kElbow](0), -(0.35 * 110 + 0.2 * 250 + 275) * kG, 1e-9);
  EXPECT_NEAR(m.d[kWrist](1), -(0.2 * 50 + 75) * kG, 1e-9);
  EXPECT_NEAR(m.d[kWrist](0), 0.0, 1e-9);
  EXPECT_NEAR(m.d[kWrist](2), 0.0, 1e-9);
}

TEST(Gravity, ElbowBentFlatByHand) {
  // Shoulder and wrist at home, alpha = 90 deg: the forearm points along +x
  // from E. The shoulder carries the same moment as the elbow (the upper arm
  // stands on it), the wrist none about its own x and z. Payload 2 kg.
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const GravityMoments<double> m =
      KnownMoments(arm, Joints({0, 0, 0}, kHalfPi, {0, 0, 0}), 2.0);
  const double e = (0.35 * 110 + 0.2 * 250 + 2.0 * 275) * kG;
  EXPECT_NEAR(m.d[kElbow](0), -e, 1e-9);
  EXPECT_NEAR(m.d[kShoulder](1), -e, 1e-9);
  EXPECT_NEAR(m.d[kShoulder](0), 0.0, 1e-9);
  // The wrist's base frame is turned by Ry(90): its z axis is {O}'s x, and
  // the hand and tool lie along it, across gravity: a moment about its y.
  EXPECT_NEAR(m.d[kWrist](1), -(0.2 * 50 + 2.0 * 75) * kG, 1e-9);
}

TEST(Gravity, MomentIsLinearInThePayload) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ArmJoints<double> q = Joints({0.3, 1.1, -0.4}, 0.9, {-1.0, 0.6, 0.2});
  const GravityMoments<double> m0 = KnownMoments(arm, q, 0.0);
  const GravityMoments<double> m1 = KnownMoments(arm, q, 1.0);
  const GravityMoments<double> m5 = KnownMoments(arm, q, 5.0);
  for (int k = 0; k < kModuleCount; ++k) {
    EXPECT_LT((m5.d[k] - m0.d[k] - 5.0 * (m1.d[k] - m0.d[k])).norm(), 1e-9);
    EXPECT_GT((m1.d[k] - m0.d[k]).norm(), 1.0) << k;
  }
}

// Virtual work: the cables' moment D_k does work D_k . omega_k on module k,
// omega_k = E_k(q_k) q_k_dot (base frame); at equilibrium E_k^T D_k equals
// the gradient of the potential energy over q_k. E_k and the gradient both
// by Jets through the same chain.
using Jet7 = ceres::Jet<double, 7>;

ArmJoints<Jet7> SeedJoints(const ArmJoints<double>& q) {
  ArmJoints<Jet7> j;
  for (int i = 0; i < 3; ++i) {
    j.shoulder(i) = Jet7(q.shoulder(i), i);
    j.wrist(i) = Jet7(q.wrist(i), 4 + i);
  }
  j.elbow = Jet7(q.elbow, 3);
  return j;
}

// Column c of E_k: vee(dR/dq_c R^T), the angular velocity (base frame) per
// unit rate of the module's coordinate c (partials index `first` + c).
Mat3<double> RateMap(const ArmGeometry<Jet7>& arm, const ArmJoints<Jet7>& q,
                     int k, int first) {
  const Mat3<Jet7> r = ModuleRotation(arm.module[k], ModuleJointVector(q, k));
  Mat3<double> e = Mat3<double>::Zero();
  for (int c = 0; c < arm.module[k].dof(); ++c) {
    Mat3<double> dr, rv;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        dr(i, j) = r(i, j).v(first + c);
        rv(i, j) = r(i, j).a;
      }
    }
    const Mat3<double> w = dr * rv.transpose();
    e.col(c) = Vec3<double>(w(2, 1), w(0, 2), w(1, 0));
  }
  return e;
}

TEST(Gravity, BalancesThePotentialEnergysGradient) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ArmGeometry<Jet7> arm_j = arm.Cast<Jet7>();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const ArmJoints<double> q =
        Joints({3.0 * u(rng), 1.2 + u(rng), 1.5 * u(rng)}, 1.2 + u(rng),
               {3.0 * u(rng), 0.8 + 0.7 * u(rng), 1.3 * u(rng)});
    const double payload = 2.5 + 2.5 * u(rng);
    const ArmJoints<Jet7> qj = SeedJoints(q);
    const Jet7 v = PotentialEnergy(arm_j, qj, Jet7(payload));
    const GravityMoments<double> m = KnownMoments(arm, q, payload);
    const int first[kModuleCount] = {0, 3, 4};
    for (int k = 0; k < kModuleCount; ++k) {
      const Mat3<double> e = RateMap(arm_j, qj, k, first[k]);
      for (int c = 0; c < arm.module[k].dof(); ++c) {
        const Vec3<double> d = internal::FromDofPart(arm.module[k], m.d[k]);
        EXPECT_NEAR(e.col(c).dot(d), v.v(first[k] + c), 1e-8)
            << "trial " << trial << " module " << k << " coordinate " << c;
      }
    }
  }
}

TEST(Gravity, TheOptimisersTensionsHoldIt) {
  // A t = D (4.1) with the minimum-norm tensions within [10 N, 250 N], at a
  // bent pose with a 1 kg payload, every module.
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ArmJoints<double> q = Joints({0.5, 0.6, 0.1}, 0.8, {0.2, 0.4, -0.1});
  const GravityMoments<double> m = KnownMoments(arm, q, 1.0);
  for (int k = 0; k < kModuleCount; ++k) {
    const ModuleGeometry<double>& g = arm.module[k];
    const Mat3<double> r = ModuleRotation(g, ModuleJointVector(q, k));
    const StructureMatrix<double> a = Structure(g, ComputeCables(g, r));
    const TensionSolution<double> t =
        MinimumNormTensions(a, m.d[k], 10.0, 250.0);
    ASSERT_EQ(t.status, TensionStatus::kOptimal) << k;
    EXPECT_LT((a * t.tensions - m.d[k]).norm(), 1e-6) << k;
    EXPECT_GE(t.tensions.minCoeff(), 10.0 - 1e-9);
    EXPECT_LE(t.tensions.maxCoeff(), 250.0 + 1e-9);
  }
}

TEST(Gravity, CompilesInFloatAndJet) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const ArmJoints<double> q = Joints({0.5, 0.6, 0.1}, 0.8, {0.2, 0.4, -0.1});
  const GravityMoments<double> d = KnownMoments(arm, q, 2.0);
  ArmJoints<float> qf;
  qf.shoulder = q.shoulder.cast<float>();
  qf.elbow = static_cast<float>(q.elbow);
  qf.wrist = q.wrist.cast<float>();
  const GravityMoments<float> f = KnownMoments(arm.Cast<float>(), qf, 2.0f);
  const GravityMoments<Jet7> j =
      KnownMoments(arm.Cast<Jet7>(), SeedJoints(q), Jet7(2.0));
  for (int k = 0; k < kModuleCount; ++k) {
    for (int c = 0; c < d.d[k].size(); ++c) {
      EXPECT_NEAR(f.d[k](c), d.d[k](c), 1e-3 * (1.0 + std::abs(d.d[k](c))));
      EXPECT_NEAR(j.d[k](c).a, d.d[k](c), 1e-9);
    }
  }
}

}  // namespace
}  // namespace cdra::core
