// The choice of position cables of the hybrid law (§5.3.1): the conditioning
// of N_force (5.2) against an independent computation (the smallest singular
// value of the force rows of an orthonormal null-space basis), its
// invariance to the wrench basis, the best choice on the thesis's modules,
// the hysteresis, and (5.2) itself: with the chosen cables, the force
// cables' tensions give back the position cables'.
#include "cdra/core/position_cables.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <random>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/rotation.h"
#include "cdra/core/tension_distribution.h"
#include "cdra/core/tilt_torsion.h"
#include "cdra/generated/prototype_arm.h"
#include "thesis_examples.h"

namespace cdra::core {
namespace {

using testing_support::FourCableExample;
using testing_support::OneDofExample;

constexpr double kPi = 3.14159265358979323846;

template <typename T>
StructureMatrix<T> StructureAt(const ModuleGeometry<T>& g, const Mat3<T>& R) {
  return Structure(g, ComputeCables(g, R));
}

// s of the file's comment, computed the long way in double: an orthonormal
// basis of ker A from the SVD, its force rows, their smallest singular value.
double ReferenceConditioning(const StructureMatrix<double>& A, CableMask mask) {
  const Eigen::MatrixXd a = A;
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::MatrixXd basis = svd.matrixV().rightCols(m - n);
  Eigen::MatrixXd force(m - n, m - n);
  for (int i = 0, j = 0; i < m; ++i) {
    if (!(mask & (1u << i))) force.row(j++) = basis.row(i);
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(force).singularValues().minCoeff();
}

Mat3<double> RandomPose(std::mt19937* rng, double tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return TiltTorsionRotation(
      Vec3<double>(u(*rng) * kPi, u(*rng) * tilt, u(*rng) * 0.5));
}

TEST(PositionCablesTest, ConditioningIsTheSmallestSingularValueOfNForce) {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kShoulder];
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const StructureMatrix<double> A = StructureAt(g, RandomPose(&rng, 0.6));
    for (unsigned mask = 1; mask < (1u << g.cables()); ++mask) {
      const CableMask subset = static_cast<CableMask>(mask);
      if (CountCables(subset) != 3) continue;
      EXPECT_NEAR(PositionConditioning(A, subset),
                  ReferenceConditioning(A, subset), 1e-9)
          << "trial " << trial << " mask " << mask;
    }
  }
}

TEST(PositionCablesTest, ConditioningDoesNotDependOnTheWrenchBasis) {
  const ModuleGeometry<double> g = FourCableExample<double>();
  const StructureMatrix<double> A =
      StructureAt(g, Mat3<double>(Ry(0.2) * Rx(-0.1)));
  Mat3<double> M;
  M << 2, 0.5, 0, -1, 3, 0.2, 0.1, 0, 0.7;
  const StructureMatrix<double> MA = M * A;
  for (const CableMask mask : {CableMask{0b0111}, CableMask{0b1011},
                               CableMask{0b1101}, CableMask{0b1110}}) {
    EXPECT_NEAR(PositionConditioning(MA, mask), PositionConditioning(A, mask),
                1e-12);
  }
}

// §4.3.5(a): the null vector is [0.707, 0.707]; either cable alone fixes the
// pose, each with s = 0.707, and the tie goes to cable 1.
TEST(PositionCablesTest, OneDofExampleEitherCable) {
  const StructureMatrix<double> A =
      StructureAt(OneDofExample<double>(), Ry(0.0));
  EXPECT_NEAR(PositionConditioning(A, CableMask{0b01}), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(PositionConditioning(A, CableMask{0b10}), std::sqrt(0.5), 1e-12);
  const PositionCableChoice best = BestPositionCables(A);
  EXPECT_EQ(best.mask, CableMask{0b01});
  EXPECT_NEAR(best.conditioning, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(PositionConditioning(A, CableMask{0b11}), 0.0);  // not n cables
}

// Two position cables with the same column of A cannot fix three DOF: on
// Table 4.1's module with cable 2 made a copy of cable 1, every choice that
// holds both is singular (s = 0), and the best one holds one of them.
TEST(PositionCablesTest, SingularChoiceHasZeroConditioning) {
  ModuleGeometry<double> g = FourCableExample<double>();
  g.base.col(1) = g.base.col(0);
  g.platform.col(1) = g.platform.col(0);
  const StructureMatrix<double> A =
      StructureAt(g, Mat3<double>(Mat3<double>::Identity()));
  EXPECT_LT(PositionConditioning(A, CableMask{0b0111}), 1e-7);
  EXPECT_GT(BestPositionCables(A).conditioning, 0.1);
  EXPECT_NE(BestPositionCables(A).mask & 0b0011, 0b0011);
}

TEST(PositionCablesTest, FloatAgreesWithDouble) {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kWrist];
  const ModuleGeometry<float> gf =
      generated::PrototypeArm<float>().module[kWrist];
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3<double> R = RandomPose(&rng, 0.5);
    const StructureMatrix<double> A = StructureAt(g, R);
    const StructureMatrix<float> Af =
        StructureAt(gf, Mat3<float>(R.cast<float>()));
    const PositionCableChoice d = BestPositionCables(A);
    const PositionCableChoice f = BestPositionCables(Af);
    EXPECT_NEAR(f.conditioning, d.conditioning, 1e-4);
    EXPECT_NEAR(PositionConditioning(Af, d.mask),
                static_cast<float>(d.conditioning), 1e-4f);
  }
}

// The selector keeps its choice while it is within the hysteresis of the
// best, and takes the best once it falls below.
TEST(PositionCablesTest, SelectorKeepsItsChoiceWithinTheHysteresis) {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kShoulder];
  PositionCableSelector selector;
  std::mt19937 rng(3);
  CableMask previous = 0;
  int switches = 0;
  for (int step = 0; step < 400; ++step) {
    // A slow sweep in torsion and tilt: many crossings of the best subset.
    const double t = step / 400.0;
    const StructureMatrix<double> A = StructureAt(
        g, TiltTorsionRotation(Vec3<double>(2 * kPi * t, 0.5, 0.0)));
    const PositionCableChoice best = BestPositionCables(A);
    const PositionCableChoice& kept = selector.Update(A);
    EXPECT_GE(kept.conditioning, kPositionCableHysteresis * best.conditioning);
    EXPECT_NEAR(kept.conditioning, PositionConditioning(A, kept.mask), 1e-12);
    if (previous != 0 && kept.mask != previous) {
      ++switches;
      // It switches only when it had to, and then to the best.
      EXPECT_LT(PositionConditioning(A, previous),
                kPositionCableHysteresis * best.conditioning);
      EXPECT_EQ(kept.mask, best.mask);
    }
    previous = kept.mask;
  }
  int best_changes = 0;
  CableMask best_previous = 0;
  for (int step = 0; step < 400; ++step) {
    const StructureMatrix<double> A = StructureAt(
        g, TiltTorsionRotation(Vec3<double>(2 * kPi * step / 400.0, 0.5, 0.0)));
    const CableMask b = BestPositionCables(A).mask;
    best_changes += best_previous != 0 && b != best_previous;
    best_previous = b;
  }
  EXPECT_GT(best_changes, 0);  // the sweep does cross between subsets
  EXPECT_LT(switches, best_changes);
  selector.Reset();
  EXPECT_EQ(selector.current().mask, 0);
}

// (5.2): the position cables' tensions from the force cables'. With the
// chosen cables, T_pos = [A# D]_pos + N_pos N_force^-1 (T_force - [A# D]_force)
// gives back the optimiser's tensions, which balance D.
TEST(PositionCablesTest, Equation52GivesBackThePositionTensions) {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kShoulder];
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> moment(-2000.0, 2000.0);
  for (int trial = 0; trial < 20; ++trial) {
    const StructureMatrix<double> A = StructureAt(g, RandomPose(&rng, 0.5));
    WrenchVector<double> D(3);
    D << moment(rng), moment(rng), moment(rng);
    const TensionSolution<double> s = MinimumNormTensions(A, D, 25.0, 250.0);
    ASSERT_EQ(s.status, TensionStatus::kOptimal);
    const CableMask pos = BestPositionCables(A).mask;
    const NullSpaceBasis<double> N = NullSpace(A);
    const CableVector<double> tp = ParticularTension(A, D);
    const int m = g.cables();
    Eigen::MatrixXd n_pos(3, m - 3), n_force(m - 3, m - 3);
    Eigen::VectorXd tp_pos(3), tp_force(m - 3), t_force(m - 3), t_pos(3);
    for (int i = 0, p = 0, f = 0; i < m; ++i) {
      if (pos & (1u << i)) {
        n_pos.row(p) = N.row(i);
        tp_pos(p) = tp(i);
        t_pos(p++) = s.tensions(i);
      } else {
        n_force.row(f) = N.row(i);
        tp_force(f) = tp(i);
        t_force(f++) = s.tensions(i);
      }
    }
    const Eigen::VectorXd from_52 =
        tp_pos + n_pos * n_force.fullPivLu().solve(t_force - tp_force);
    EXPECT_LT((from_52 - t_pos).cwiseAbs().maxCoeff(), 1e-8) << trial;
  }
}

// A rigid rotation's cable rates, seen by the position cables alone, give
// back every cable's (l_dot = J omega, (4.2)): the rates the force cables of
// the hybrid law are damped against. The reference is a central difference
// of the cable lengths (3.13) along the rotation, independent of A.
TEST(PositionCablesTest, ImpliedRatesAreTheRigidMotionsRates) {
  for (int module : {kShoulder, kElbow, kWrist}) {
    const ModuleGeometry<double> g =
        generated::PrototypeArm<double>().module[module];
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      const JointVector<double> alpha =
          JointVector<double>::Constant(1, 0.8 * u(rng));
      const Mat3<double> R = g.type == JointType::kRevolute
                                 ? ModuleRotation(g, alpha)
                                 : RandomPose(&rng, 0.5);
      Vec3<double> omega(u(rng), u(rng), u(rng));
      if (g.type == JointType::kRevolute) omega = {0.0, omega.y(), 0.0};
      const double h = 1e-6;
      const auto turned = [&](double t) {
        return Mat3<double>(
            Eigen::AngleAxisd(omega.norm() * t, omega.normalized()) * R);
      };
      const CableVector<double> rate =
          (CableLengths(g, turned(h)) - CableLengths(g, turned(-h))) / (2 * h);
      const StructureMatrix<double> A = StructureAt(g, R);
      const CableMask pos = BestPositionCables(A).mask;
      const CableVector<double> implied = ImpliedCableRates(A, pos, rate);
      EXPECT_LT((implied - rate).cwiseAbs().maxCoeff(),
                1e-6 * rate.cwiseAbs().maxCoeff())
          << module << " " << trial;
    }
  }
}

// A choice without n cables, or a singular one, implies no motion.
TEST(PositionCablesTest, ImpliedRatesOfNoChoiceAreZero) {
  const ModuleGeometry<double> g =
      generated::PrototypeArm<double>().module[kShoulder];
  const Mat3<double> home = Mat3<double>::Identity();
  const StructureMatrix<double> A = StructureAt(g, home);
  const CableVector<double> rate = CableVector<double>::Ones(g.cables());
  EXPECT_EQ(ImpliedCableRates(A, CableMask{0x03}, rate).cwiseAbs().maxCoeff(),
            0.0);
}

// The force cables' share of a moment the position cables could not exert:
// with m - n = n force cables the share exerts it exactly, A_force d = W,
// and the position cables get none of it. The thesis's four-cable example
// (one force cable for three DOF) gets the least-squares share, the
// component of W along its one column.
TEST(PositionCablesTest, ForceCablesShareExertsTheUnexertedMoment) {
  for (int module : {kShoulder, kElbow, kWrist}) {
    const ModuleGeometry<double> g =
        generated::PrototypeArm<double>().module[module];
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      const JointVector<double> alpha =
          JointVector<double>::Constant(1, u(rng));
      const Mat3<double> R = g.type == JointType::kRevolute
                                 ? ModuleRotation(g, alpha)
                                 : RandomPose(&rng, 0.6);
      const StructureMatrix<double> A = StructureAt(g, R);
      const CableMask pos = BestPositionCables(A).mask;
      JointVector<double> w(A.rows());
      for (int k = 0; k < w.size(); ++k) w(k) = 1000.0 * u(rng);
      const CableVector<double> share = ForceCableShares(A, pos, w);
      EXPECT_LT((A * share - w).norm(), 1e-9 * w.norm()) << module;
      for (int i = 0; i < g.cables(); ++i) {
        if (pos & (1u << i)) {
          EXPECT_EQ(share(i), 0.0);
        }
      }
    }
  }
  const ModuleGeometry<double> g = FourCableExample<double>();
  const Mat3<double> home = Mat3<double>::Identity();
  const StructureMatrix<double> A = StructureAt(g, home);
  const CableMask pos = 0x07;  // cable 4 alone on tension
  const JointVector<double> w = Vec3<double>(300.0, -200.0, 100.0);
  const CableVector<double> share = ForceCableShares(A, pos, w);
  const Vec3<double> a4 = A.col(3);
  EXPECT_NEAR(share(3), a4.dot(w) / a4.squaredNorm(), 1e-9 * w.norm());
  EXPECT_EQ(share.head(3).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace cdra::core
