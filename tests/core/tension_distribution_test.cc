// The exact optimal tensions of the hybrid law (§5.3.1, 5.1-5.2, 4.6-4.8) on
// the thesis' worked examples: §4.3.5(a) (1-DOF, two cables: a closed form)
// and Table 4.1 (3-DOF, four cables), checked against the KKT conditions and
// against every sampled feasible point, and refused where no tensions within
// the limits balance the wrench.
#include "cdra/core/tension_distribution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/rotation.h"
#include "cdra/core/tilt_torsion.h"
#include "cdra/generated/prototype_arm.h"
#include "thesis_examples.h"

namespace cdra::core {
namespace {

using testing_support::FourCableExample;
using testing_support::OneDofExample;

template <typename T>
class TensionDistributionTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TensionDistributionTest, Scalars);

template <typename T>
StructureMatrix<T> StructureAt(const ModuleGeometry<T>& g, const Mat3<T>& R) {
  return Structure(g, ComputeCables(g, R));
}

template <typename T>
double Tol() {
  return sizeof(T) == sizeof(float) ? 2e-3 : 1e-9;
}

template <typename T>
WrenchVector<T> Wrench(std::initializer_list<double> values) {
  WrenchVector<T> w(static_cast<int>(values.size()));
  int i = 0;
  for (const double v : values) w(i++) = T(v);
  return w;
}

// |v| in double, element by element (Eigen's vectorised norm of a
// 3-at-most float vector trips GCC 12's -Warray-bounds).
template <typename V>
double Norm(const V& v) {
  double sum = 0;
  for (int i = 0; i < v.size(); ++i) {
    sum += static_cast<double>(v(i)) * static_cast<double>(v(i));
  }
  return std::sqrt(sum);
}

// §4.3.5(a) pose I: A = [-82.19, 82.19], N = [0.707, 0.707]. For M_y = 1000
// N mm, A# D = [-6.083, 6.083]; with t_min = 5 the minimum-norm tensions put
// cable 1 on its bound: lambda = (5 + 6.083) / 0.707, T = [5, 17.166].
TYPED_TEST(TensionDistributionTest, OneDofClosedForm) {
  using T = TypeParam;
  const StructureMatrix<T> A = StructureAt(OneDofExample<T>(), Ry<T>(T(0)));
  const T a = A(0, 1);
  const TensionSolution<T> s =
      MinimumNormTensions(A, Wrench<T>({1000.0}), T(5), T(200));
  ASSERT_EQ(s.status, TensionStatus::kOptimal);
  EXPECT_EQ(s.active, 1);
  EXPECT_EQ(s.bound[0], TensionBound::kLower);
  EXPECT_EQ(s.bound[1], TensionBound::kFree);
  const double t2 = 5.0 + 1000.0 / static_cast<double>(a);  // A T = D
  EXPECT_NEAR(static_cast<double>(s.tensions(0)), 5.0, Tol<T>());
  EXPECT_NEAR(static_cast<double>(s.tensions(1)), t2, 100 * Tol<T>());
  EXPECT_NEAR(t2, 17.166, 1e-3);
  EXPECT_GT(static_cast<double>(s.multipliers(0)), 0.0);  // pushes up on T_1
}

// No wrench and a level target inside the limits: the tensions are the
// target projected onto the null space, every cable free.
TYPED_TEST(TensionDistributionTest, LevelTargetWithoutLoadIsAProjection) {
  using T = TypeParam;
  const StructureMatrix<T> A =
      StructureAt(FourCableExample<T>(), Ry<T>(T(0.3)));
  const CableVector<T> c = CableVector<T>::Constant(4, T(20));
  const TensionSolution<T> s =
      OptimalTensions(A, Wrench<T>({0, 0, 0}), T(5), T(100), c);
  ASSERT_EQ(s.status, TensionStatus::kOptimal);
  EXPECT_EQ(s.active, 0);
  const CableVector<T> projected = HomogeneousTension(A, c);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(static_cast<double>(s.tensions(i)),
                static_cast<double>(projected(i)), 100 * Tol<T>());
  }
}

// Table 4.1's module has one null vector (r = 1), where the exact answer has
// an independent closed form: the feasible lambda form the interval where
// every cable is within its limits, and the optimum is the unconstrained
// lambda N^T (c - A# D) / N^T N clamped to it. Every other trial aims at a
// level above t_max (c = 400 N), so that the optimum is the interval's upper
// end as often as its lower one. The solver must agree, and say infeasible
// exactly when the interval is empty.
TYPED_TEST(TensionDistributionTest, AgreesWithTheIntervalOfLambda) {
  using T = TypeParam;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.6, 0.6);
  std::uniform_real_distribution<double> moment(-1500.0, 1500.0);
  const double t_min = 5, t_max = 150;
  int with_bounds = 0;
  int infeasible = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    const Vec3<T> q(T(angle(rng)), T(angle(rng) + 0.6), T(angle(rng)));
    const StructureMatrix<T> A =
        StructureAt(FourCableExample<T>(), TiltTorsionRotation(q));
    const WrenchVector<T> D =
        Wrench<T>({moment(rng), moment(rng), moment(rng)});
    const double level = trial % 2 ? 400.0 : 0.0;
    const TensionSolution<T> s =
        OptimalTensions(A, D, T(t_min), T(t_max),
                        CableVector<T>(CableVector<T>::Constant(4, T(level))));
    const Eigen::VectorXd n = NullSpace(A).col(0).template cast<double>();
    const Eigen::VectorXd tp = ParticularTension(A, D).template cast<double>();
    const double free =
        n.dot(Eigen::VectorXd::Constant(4, level) - tp) / n.squaredNorm();
    double lo = -1e300, hi = 1e300;
    for (int i = 0; i < 4; ++i) {
      const double a = (t_min - tp(i)) / n(i), b = (t_max - tp(i)) / n(i);
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    }
    const double margin = 1e3 * Tol<T>();  // cases too close to call in float
    if (hi < lo - margin) {
      EXPECT_EQ(s.status, TensionStatus::kInfeasible);
      ++infeasible;
      continue;
    }
    if (hi < lo + margin) continue;
    ASSERT_EQ(s.status, TensionStatus::kOptimal);
    const double lambda = std::min(std::max(free, lo), hi);
    with_bounds += s.active > 0;
    EXPECT_EQ(s.active > 0, lambda != free);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(static_cast<double>(s.tensions(i)), tp(i) + lambda * n(i),
                  100 * Tol<T>() * (1.0 + std::abs(lambda)));
    }
    const WrenchVector<T> balance = A.lazyProduct(s.tensions);
    WrenchVector<T> residual(3);
    for (int i = 0; i < 3; ++i) residual(i) = balance(i) - D(i);
    EXPECT_LT(Norm(residual), Tol<T>() * (1.0 + Norm(D)));
  }
  EXPECT_GT(with_bounds, 5);  // the bounds mattered in a fair share of trials
  EXPECT_GT(infeasible, 0);   // and some wrenches were beyond the limits
}

// The prototype's shoulder (six cables, r = 3): several cables on their bounds
// at once, and no feasible move in the null space around the solution lowers
// |T|.
TYPED_TEST(TensionDistributionTest, ShoulderOptimumUnderLoad) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  std::uniform_real_distribution<double> moment(-3000.0, 3000.0);
  std::normal_distribution<double> step(0.0, 1.0);
  int several_bounds = 0;
  int optimal = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(trial);
    const Vec3<T> q(T(angle(rng)), T(angle(rng) + 0.5), T(angle(rng)));
    const StructureMatrix<T> A = StructureAt(g, TiltTorsionRotation(q));
    const WrenchVector<T> D =
        Wrench<T>({moment(rng), moment(rng), moment(rng)});
    const T t_min(5), t_max(200);
    const TensionSolution<T> s = MinimumNormTensions(A, D, t_min, t_max);
    if (s.status != TensionStatus::kOptimal) continue;
    ++optimal;
    several_bounds += s.active >= 2;
    const NullSpaceBasis<T> N = NullSpace(A);
    ASSERT_EQ(N.cols(), 3);
    const double best = static_cast<double>(s.tensions.squaredNorm());
    for (int k = 0; k < 3000; ++k) {
      Vec3<T> d(T(step(rng)), T(step(rng)), T(step(rng)));
      d *= T(0.05 + 3.0 * (k % 10) / 10.0);
      const CableVector<T> t = s.tensions + N.lazyProduct(d);
      if (t.minCoeff() < t_min || t.maxCoeff() > t_max) continue;
      EXPECT_GE(static_cast<double>(t.squaredNorm()),
                best * (1.0 - 10 * Tol<T>()));
    }
  }
  EXPECT_GT(optimal, 30);
  EXPECT_GT(several_bounds, 3);
}

// A wrench the limits cannot balance: refused, not clipped.
TYPED_TEST(TensionDistributionTest, InfeasibleWithinTheLimits) {
  using T = TypeParam;
  const StructureMatrix<T> A = StructureAt(OneDofExample<T>(), Ry<T>(T(0)));
  // T_2 - T_1 = 1e5 / 82.19 > t_max - t_min = 95.
  const TensionSolution<T> s =
      MinimumNormTensions(A, Wrench<T>({1e5}), T(5), T(100));
  EXPECT_EQ(s.status, TensionStatus::kInfeasible);
}

// A warm start changes how soon the optimum is found, not the answer: along
// a path of shoulder poses under a moment, warm (the last step's active set),
// wrong (an arbitrary set) and cold starts give the same tensions and the
// same verdict.
TYPED_TEST(TensionDistributionTest, AWarmStartGivesTheSameAnswer) {
  using T = TypeParam;
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  TensionBound last[kMaxCables] = {};
  TensionBound wrong[kMaxCables] = {TensionBound::kUpper, TensionBound::kLower,
                                    TensionBound::kFree,  TensionBound::kFree,
                                    TensionBound::kFree,  TensionBound::kUpper};
  int warm_hits = 0;
  for (int k = 0; k <= 200; ++k) {
    const T s = T(k / 200.0);
    const StructureMatrix<T> A = StructureAt(
        g, TiltTorsionRotation(Vec3<T>(T(-1) + s, T(0.9) * s, T(0.3) * s)));
    const WrenchVector<T> D = Wrench<T>({2000.0, -1500.0, 300.0});
    const TensionSolution<T> cold = MinimumNormTensions(A, D, T(24.5), T(200));
    const TensionSolution<T> warm =
        MinimumNormTensions(A, D, T(24.5), T(200), last);
    const TensionSolution<T> off =
        MinimumNormTensions(A, D, T(24.5), T(200), wrong);
    ASSERT_EQ(warm.status, cold.status) << k;
    ASSERT_EQ(off.status, cold.status) << k;
    if (cold.status != TensionStatus::kOptimal) continue;
    bool same_set = true;
    for (int i = 0; i < g.cables(); ++i) {
      same_set = same_set && last[i] == cold.bound[i];
      EXPECT_NEAR(static_cast<double>(warm.tensions(i)),
                  static_cast<double>(cold.tensions(i)), 10 * Tol<T>());
      EXPECT_NEAR(static_cast<double>(off.tensions(i)),
                  static_cast<double>(cold.tensions(i)), 10 * Tol<T>());
      last[i] = cold.bound[i];
    }
    warm_hits += same_set;
  }
  EXPECT_GT(warm_hits, 150);  // the active set rarely changes along a path
}

// The KKT conditions of the optimum, checked in T itself, in double, from A
// (not from the lambda form the solver works in): A T = D; every cable
// within [t_min, t_max] and a bound cable on its bound; multipliers of the
// right sign and 0 on a free cable; and stationarity, T - c - nu in the row
// space of A (its null-space part (I - A# A)(T - c - nu), 4.6, vanishes).
template <typename T>
void ExpectKkt(const StructureMatrix<T>& A, const WrenchVector<T>& D,
               double t_min, double t_max, const CableVector<T>& c,
               const TensionSolution<T>& s) {
  const StructureMatrix<double> a = A.template cast<double>();
  const int m = static_cast<int>(a.cols());
  const CableVector<double> t = s.tensions.template cast<double>();
  const CableVector<double> nu = s.multipliers.template cast<double>();
  const WrenchVector<double> balance = a.lazyProduct(t);
  for (int k = 0; k < a.rows(); ++k) {
    EXPECT_NEAR(balance(k), static_cast<double>(D(k)),
                Tol<T>() * (1.0 + Norm(D)));
  }
  const double tol = 10 * Tol<T>() * (1.0 + t_max);
  int active = 0;
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(t(i), t_min - tol) << i;
    EXPECT_LE(t(i), t_max + tol) << i;
    switch (s.bound[i]) {
      case TensionBound::kFree:
        EXPECT_EQ(nu(i), 0.0) << i;
        break;
      case TensionBound::kLower:
        EXPECT_NEAR(t(i), t_min, tol) << i;
        EXPECT_GE(nu(i), -tol) << i;
        ++active;
        break;
      case TensionBound::kUpper:
        EXPECT_NEAR(t(i), t_max, tol) << i;
        EXPECT_LE(nu(i), tol) << i;
        ++active;
        break;
    }
  }
  EXPECT_EQ(s.active, active);
  const CableVector<double> g = t - c.template cast<double>() - nu;
  const CableVector<double> null_part = HomogeneousTension(a, g);
  EXPECT_LT(Norm(null_part), 10 * Tol<T>() * (1.0 + Norm(t)));
}

// The split of one call: Z orthonormal with A Z = 0, T_p = A# D (the
// pseudo-inverse of 4.6, computed the other way) orthogonal to Z, and
// lambda_0 = Z^T (c - T_p), on every module; a rank-deficient A is refused.
TYPED_TEST(TensionDistributionTest, TheSplitHasAnOrthonormalNullBasis) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(trial);
    const ModuleGeometry<T>& g = arm.module[trial % 3];
    const int n = g.dof();
    const int m = g.cables();
    JointVector<T> q(n);
    for (int k = 0; k < n; ++k) q(k) = T(0.7 * u(rng));
    const StructureMatrix<T> A = StructureAt(g, ModuleRotation(g, q));
    WrenchVector<T> D(n);
    for (int k = 0; k < n; ++k) D(k) = T(3000.0 * u(rng));
    CableVector<T> c(m);
    for (int i = 0; i < m; ++i) c(i) = T(50.0 * (u(rng) + 1.0));
    internal::TensionProblem<T> p;
    ASSERT_TRUE(internal::MakeTensionProblem(A, D, T(5), T(200), c, &p));
    ASSERT_EQ(p.m, m);
    ASSERT_EQ(p.r, m - n);
    const CableVector<T> tp = ParticularTension(A, D);
    const double eps = Tol<T>();
    for (int i = 0; i < m; ++i) {
      EXPECT_NEAR(static_cast<double>(p.tp[i]), static_cast<double>(tp(i)),
                  eps * (1.0 + Norm(tp)));
    }
    for (int a = 0; a < p.r; ++a) {
      for (int b = 0; b < p.r; ++b) {
        double dot = 0;
        for (int i = 0; i < m; ++i) {
          dot +=
              static_cast<double>(p.z[i][a]) * static_cast<double>(p.z[i][b]);
        }
        EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, eps);
      }
      double along_tp = 0;
      double lambda0 = 0;
      for (int i = 0; i < m; ++i) {
        along_tp += static_cast<double>(p.z[i][a]) * static_cast<double>(tp(i));
        lambda0 += static_cast<double>(p.z[i][a]) *
                   static_cast<double>(c(i) - p.tp[i]);
      }
      EXPECT_NEAR(along_tp, 0.0, eps * (1.0 + Norm(tp)));
      EXPECT_NEAR(static_cast<double>(p.lambda0[a]), lambda0,
                  eps * (1.0 + Norm(c)));
      for (int k = 0; k < n; ++k) {
        double az = 0;
        for (int i = 0; i < m; ++i) {
          az += static_cast<double>(A(k, i)) * static_cast<double>(p.z[i][a]);
        }
        EXPECT_NEAR(az, 0.0,
                    eps * static_cast<double>(A.cwiseAbs().maxCoeff()));
      }
    }
    if (n == 3) {
      StructureMatrix<T> dependent = A;
      dependent.row(2) = A.row(0) - T(2) * A.row(1);
      EXPECT_FALSE(
          internal::MakeTensionProblem(dependent, D, T(5), T(200), c, &p));
      EXPECT_EQ(MinimumNormTensions(dependent, D, T(5), T(200)).status,
                TensionStatus::kSingular);
    }
  }
}

// The Farkas check of an infeasible verdict. §4.3.5(a) pose I under M_y =
// 9370 N mm needs T_2 - T_1 = 9370 / 82.19 = 114 N > t_max - t_min = 95 N:
// the rows T_1 >= t_min and T_2 <= t_max, weighted 1 and 1 (their null rows
// cancel), prove it; the opposite pair, negative weights, or weights that
// leave the null rows uncancelled with too small a margin to make up for it,
// prove nothing. And on feasible shoulder problems no weights on any rows
// ever pass the check.
TYPED_TEST(TensionDistributionTest, TheFarkasCheckPassesOnlyWhatItProves) {
  using T = TypeParam;
  {
    const StructureMatrix<T> A = StructureAt(OneDofExample<T>(), Ry<T>(T(0)));
    internal::TensionProblem<T> p;
    ASSERT_TRUE(
        internal::MakeTensionProblem(A, Wrench<T>({9370.0}), T(5), T(100),
                                     CableVector<T>::Zero(2).eval(), &p));
    const int proof[2] = {0, 2 + 1};     // T_1 >= t_min, T_2 <= t_max
    const int opposite[2] = {2 + 0, 1};  // T_1 <= t_max, T_2 >= t_min
    const T ones[2] = {T(1), T(1)};
    const T uneven[2] = {T(1), T(0.2)};
    const T negative[2] = {T(-1), T(-1)};
    EXPECT_TRUE(internal::FarkasCertifies(p, proof, ones, 2));
    EXPECT_FALSE(internal::FarkasCertifies(p, opposite, ones, 2));
    EXPECT_FALSE(internal::FarkasCertifies(p, proof, uneven, 2));
    EXPECT_FALSE(internal::FarkasCertifies(p, opposite, negative, 2));
    EXPECT_EQ(MinimumNormTensions(A, Wrench<T>({9370.0}), T(5), T(100)).status,
              TensionStatus::kInfeasible);
  }
  const ModuleGeometry<T> g = generated::PrototypeArm<T>().module[kShoulder];
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> row(0, 2 * g.cables() - 1);
  int feasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3<T> q(T(0.5 * u(rng)), T(0.5 * u(rng) + 0.5), T(0.5 * u(rng)));
    const StructureMatrix<T> A = StructureAt(g, TiltTorsionRotation(q));
    const WrenchVector<T> D =
        Wrench<T>({1500.0 * u(rng), 1500.0 * u(rng), 1500.0 * u(rng)});
    if (MinimumNormTensions(A, D, T(24.5), T(200)).status !=
        TensionStatus::kOptimal) {
      continue;
    }
    ++feasible;
    internal::TensionProblem<T> p;
    ASSERT_TRUE(internal::MakeTensionProblem(
        A, D, T(24.5), T(200), CableVector<T>::Zero(6).eval(), &p));
    for (int k = 0; k < 200; ++k) {
      int rows[4];
      T y[4];
      const int count = 1 + k % 4;
      for (int j = 0; j < count; ++j) {
        rows[j] = row(rng);
        y[j] = T(u(rng) + 1.0);
      }
      EXPECT_FALSE(internal::FarkasCertifies(p, rows, y, count)) << trial;
    }
  }
  EXPECT_GT(feasible, 20);
}

// The dual method agrees with the exhaustive enumeration, optimum for
// optimum and verdict for verdict, on every module of the arm over seeded
// poses, moments (up to infeasible), bounds and targets; it reaches the
// verdict itself, without the fallback; every optimum meets the KKT
// conditions checked in T; and the run-time-size path any module may take
// gives the same answers as the compile-time one OptimalTensions takes for
// the prototype's.
TYPED_TEST(TensionDistributionTest, TheDualMethodAgreesWithTheEnumeration) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int optimal = 0;
  int infeasible = 0;
  int dual_alone = 0;
  for (int trial = 0; trial < 600; ++trial) {
    SCOPED_TRACE(trial);
    const ModuleGeometry<T>& g = arm.module[trial % 3];
    const int n = g.dof();
    const int m = g.cables();
    JointVector<T> q(n);
    for (int k = 0; k < n; ++k) q(k) = T(0.7 * u(rng));
    const StructureMatrix<T> A = StructureAt(g, ModuleRotation(g, q));
    WrenchVector<T> D(n);
    const double scale = trial % 4 == 0 ? 20000.0 : 4000.0;
    for (int k = 0; k < n; ++k) D(k) = T(scale * u(rng));
    const T t_min = T(5.0 + 20.0 * (u(rng) + 1.0));
    const T t_max = T(120.0 + 80.0 * (u(rng) + 1.0));
    // Every fifth trial aims at a level (§4.4), the rest at 0 (5.2).
    const CableVector<T> c =
        CableVector<T>::Constant(m, trial % 5 == 0 ? T(60) : T(0));
    const TensionSolution<T> s = OptimalTensions(A, D, t_min, t_max, c);
    const TensionSolution<T> generic =
        internal::SolveTensions<0, 0>(A, D, t_min, t_max, c, nullptr);
    ASSERT_EQ(generic.status, s.status);
    internal::TensionProblem<T> p;
    ASSERT_TRUE(internal::MakeTensionProblem(A, D, t_min, t_max, c, &p));
    TensionSolution<T> e;
    internal::EnumerateActiveSets(p, &e);
    ASSERT_EQ(s.status, e.status);
    internal::KktPoint<T> x;
    const TensionStatus dual = internal::DualActiveSet(p, &x);
    TensionSolution<T> checked;
    dual_alone += dual == e.status && (dual != TensionStatus::kOptimal ||
                                       internal::CheckKkt(p, x, &checked));
    if (s.status != TensionStatus::kOptimal) {
      ++infeasible;
      continue;
    }
    ++optimal;
    for (int i = 0; i < m; ++i) {
      EXPECT_NEAR(static_cast<double>(s.tensions(i)),
                  static_cast<double>(e.tensions(i)), 100 * Tol<T>());
      EXPECT_NEAR(static_cast<double>(generic.tensions(i)),
                  static_cast<double>(s.tensions(i)), Tol<T>());
      EXPECT_EQ(generic.bound[i], s.bound[i]);
    }
    ExpectKkt(A, D, static_cast<double>(t_min), static_cast<double>(t_max), c,
              s);
  }
  EXPECT_GT(optimal, 200);
  EXPECT_GT(infeasible, 50);
  EXPECT_GE(dual_alone, 597) << "of 600";
}

}  // namespace
}  // namespace cdra::core
