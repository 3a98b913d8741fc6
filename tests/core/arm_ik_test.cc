// Arm inverse kinematics (§3.4.1(b)): Table 3.1, FK/IK round trips on random
// feasible postures (prototype and rotated mounts), the redundancy angle,
// unreachable and infeasible poses, and no heap use; double and float.
//
// Eigen's run-time heap check must be switched on before Eigen is included;
// eigen_assert is made to count failures instead of aborting, so the check
// also works in release builds (NDEBUG).
#define EIGEN_RUNTIME_NO_MALLOC
namespace cdra::core::test {
inline int eigen_assert_failures = 0;
}  // namespace cdra::core::test
#define eigen_assert(x)       \
  ((x) ? static_cast<void>(0) \
       : static_cast<void>(++::cdra::core::test::eigen_assert_failures))

#include "cdra/core/arm_ik.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "cdra/core/lie.h"
#include "cdra/core/tilt_torsion.h"
#include "cdra/generated/prototype_arm.h"
#include "cdra/generated/table_3_1.h"

namespace cdra::core {
namespace {

// Table 3.1 (tests/data/table_3_1.yaml): the four tool poses and their 14
// cable lengths.
using generated::kTable31;
using generated::Table31Row;

// The table's pose with its rotation re-orthonormalised (nearest rotation,
// U V^T of the SVD).
template <typename T>
RigidTransform<T> TablePose(const Table31Row& row) {
  Mat3<double> r;
  r << row.pose[0], row.pose[1], row.pose[2], row.pose[4], row.pose[5],
      row.pose[6], row.pose[8], row.pose[9], row.pose[10];
  const Eigen::JacobiSVD<Mat3<double>> svd(
      r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  RigidTransform<double> x;
  x.R = svd.matrixU() * svd.matrixV().transpose();
  x.p = Vec3<double>(row.pose[3], row.pose[7], row.pose[11]);
  return x.Cast<T>();
}

template <typename T>
double MaxLengthError(const ArmIkResult<T>& r, const Table31Row& row) {
  double e = 0;
  int k = 0;
  for (int i = 0; i < kModuleCount; ++i) {
    for (int j = 0; j < r.lengths[i].size(); ++j) {
      e = std::max(
          e, std::abs(static_cast<double>(r.lengths[i](j)) - row.lengths[k++]));
    }
  }
  return k == 14 ? e : 1e9;
}

template <typename T>
ArmIkResult<T> FixedAngleIk(const ArmGeometry<T>& arm,
                            const RigidTransform<T>& pose, T theta) {
  ArmIkOptions<T> options;
  options.optimise = false;
  options.theta_os2 = theta;
  return SolveArmIk(arm, pose, options);
}

// The 1-D search of the issue: theta_os2 minimising the largest deviation
// from the table's 14 lengths (a fine sweep, then golden-section refinement).
template <typename T>
T MatchTableAngle(const ArmGeometry<T>& arm, const RigidTransform<T>& pose,
                  const Table31Row& row) {
  constexpr int kSweep = 3600;
  const T step = T(2) * Pi<T>() / T(kSweep);
  const auto error = [&](T theta) {
    return MaxLengthError(FixedAngleIk(arm, pose, theta), row);
  };
  int best = 0;
  for (int k = 1; k < kSweep; ++k) {
    if (error(step * T(k)) < error(step * T(best))) best = k;
  }
  const T g = (std::sqrt(T(5)) - T(1)) / T(2);
  T a = step * T(best - 1), b = step * T(best + 1);
  for (int it = 0; it < 40; ++it) {
    const T x1 = b - g * (b - a), x2 = a + g * (b - a);
    (error(x1) < error(x2) ? b : a) = error(x1) < error(x2) ? x2 : x1;
  }
  return (a + b) / T(2);
}

template <typename T>
class ArmIkTest : public ::testing::Test {
 protected:
  // FK(IK(pose)) tolerance, mm (the 1e-9 mm double, 1e-3 mm float),
  // and for rotations.
  static T PoseTol() { return std::is_same_v<T, float> ? T(1e-3) : T(1e-9); }
  static T RotTol() { return std::is_same_v<T, float> ? T(1e-5) : T(1e-13); }

  // Random joints within the limits, kept only where all three modules are
  // tension-closed.
  void RandomFeasibleRotations(const ArmGeometry<T>& arm,
                               Mat3<T> (&r)[kModuleCount]) {
    const T deg = Pi<T>() / T(180);
    for (;;) {
      r[kShoulder] = TiltTorsionRotation(
          Vec3<T>(Uniform(-Pi<T>(), Pi<T>()), Uniform(T(0), T(140) * deg),
                  Uniform(T(-90) * deg, T(90) * deg)));
      r[kElbow] = Ry<T>(Uniform(T(0), T(140) * deg));
      r[kWrist] = TiltTorsionRotation(
          Vec3<T>(Uniform(-Pi<T>(), Pi<T>()), Uniform(T(0), T(90) * deg),
                  Uniform(T(-80) * deg, T(80) * deg)));
      bool ok = true;
      for (int i = 0; i < kModuleCount; ++i) {
        const ModuleGeometry<T>& g = arm.module[i];
        ok = ok && WithinLimits(g, ModuleJoints(g, r[i])) &&
             IsTensionClosed(Structure(g, ComputeCables(g, r[i])));
      }
      if (ok) return;
    }
  }
  T Uniform(T lo, T hi) {
    return std::uniform_real_distribution<T>(lo, hi)(rng_);
  }

  void ExpectPoseNear(const RigidTransform<T>& a, const RigidTransform<T>& b) {
    EXPECT_LT((a.p - b.p).norm(), PoseTol());
    EXPECT_LT((a.R - b.R).norm(), RotTol());
  }

  std::mt19937 rng_{2008};
};

using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(ArmIkTest, Scalars);

// Table 3.1: some theta_os2 reproduces all 14 lengths within 0.15 mm, and the
// optimised solution's m_J is at least the table posture's ((ii), (iii) are
// 2 % and 1 % below the maximum, (i), (iv) at it within 0.5 deg:
// docs/conventions.md, "Table 3.1").
TYPED_TEST(ArmIkTest, ReproducesTable31) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (const Table31Row& row : kTable31) {
    const RigidTransform<T> pose = TablePose<T>(row);
    const ArmIkResult<T> table =
        FixedAngleIk(arm, pose, MatchTableAngle(arm, pose, row));
    ASSERT_EQ(table.status, IkStatus::kOk);
    EXPECT_LT(MaxLengthError(table, row), 0.15);
    EXPECT_TRUE(table.feasible) << table.reasons;
    const ArmIkResult<T> best = SolveArmIk(arm, pose);
    ASSERT_EQ(best.status, IkStatus::kOk);
    EXPECT_TRUE(best.feasible) << best.reasons;
    EXPECT_GE(best.manipulability, table.manipulability);
    // The largest gap, posture (ii)'s, is about 2 % (docs/conventions.md).
    EXPECT_LT(best.manipulability, T(1.03) * table.manipulability);
    this->ExpectPoseNear(
        ToolPose(arm, best.rotation[0], best.rotation[1], best.rotation[2]),
        pose);
  }
}

TYPED_TEST(ArmIkTest, ForwardChainOfSolutionReproducesRandomPoses) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  int feasible = 0;
  constexpr int kPoses = 200;
  for (int k = 0; k < kPoses; ++k) {
    Mat3<T> r[kModuleCount];
    this->RandomFeasibleRotations(arm, r);
    const RigidTransform<T> pose = ToolPose(arm, r[0], r[1], r[2]);
    const ArmIkResult<T> ik = SolveArmIk(arm, pose);
    ASSERT_EQ(ik.status, IkStatus::kOk);
    this->ExpectPoseNear(
        ToolPose(arm, ik.rotation[0], ik.rotation[1], ik.rotation[2]), pose);
    EXPECT_EQ(ik.feasible, ik.reasons == 0);
    EXPECT_GE(ik.theta_os2, T(0));
    EXPECT_LT(ik.theta_os2, T(2) * Pi<T>());
    feasible += ik.feasible;
  }
  // Every pose has a feasible posture; 72 samples may miss a narrow window.
  EXPECT_GE(feasible, kPoses * 95 / 100);
}

// With the posture's own theta_os2 the IK returns that posture: its joints
// and cable lengths. theta_os2 is the angle of R_OS R_OS1^T about S->W.
TYPED_TEST(ArmIkTest, GivenAngleRecoversThePosture) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const T tol = std::is_same_v<T, float> ? T(2e-3) : T(1e-9);
  for (int k = 0; k < 100; ++k) {
    Mat3<T> r[kModuleCount];
    this->RandomFeasibleRotations(arm, r);
    const RigidTransform<T> pose = ToolPose(arm, r[0], r[1], r[2]);
    const Mat3<T> r_os1 = FixedAngleIk(arm, pose, T(0)).rotation[kShoulder];
    const Vec3<T> sw = (pose * arm.tool.Inverse()).p - arm.mount[kShoulder].p;
    const Vec3<T> w = LogSo3<T>(r[kShoulder] * r_os1.transpose());
    EXPECT_LT(w.cross(sw).norm(), tol * sw.norm());  // a turn about S->W
    const ArmIkResult<T> ik =
        FixedAngleIk(arm, pose, T(w.dot(sw.normalized())));
    for (int i = 0; i < kModuleCount; ++i) {
      const JointVector<T> q = ModuleJoints(arm.module[i], r[i]);
      const CableVector<T> lengths = CableLengths(arm.module[i], r[i]);
      EXPECT_LT((ik.rotation[i] - r[i]).norm(), tol);
      for (int j = 0; j < lengths.size(); ++j)
        EXPECT_NEAR(ik.lengths[i](j), lengths(j), tol);
      if (i == kElbow) {
        EXPECT_NEAR(ik.joints.elbow, q(0), tol);
      }
    }
    EXPECT_TRUE(ik.feasible);
  }
}

// The optimum is local: no feasible angle within 1 deg of it has a larger
// m_J.
TYPED_TEST(ArmIkTest, OptimisedAngleIsALocalMaximum) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const T deg = Pi<T>() / T(180);
  const T rel = std::is_same_v<T, float> ? T(1e-5) : T(1e-9);
  for (int k = 0; k < 40; ++k) {
    Mat3<T> r[kModuleCount];
    this->RandomFeasibleRotations(arm, r);
    const RigidTransform<T> pose = ToolPose(arm, r[0], r[1], r[2]);
    const ArmIkResult<T> best = SolveArmIk(arm, pose);
    if (!best.feasible) continue;
    for (int j = -50; j <= 50; ++j) {
      const ArmIkResult<T> near =
          FixedAngleIk(arm, pose, best.theta_os2 + T(j) * deg / T(50));
      const bool shoulder_wrist_ok =
          (near.reasons &
           ~static_cast<uint32_t>(kElbowLimits | kElbowClosure)) == 0;
      if (shoulder_wrist_ok) {
        EXPECT_LE(near.manipulability, best.manipulability * (T(1) + rel)) << j;
      }
    }
  }
}

// Mounts that rotate and a tool that is turned: the general elbow equation
// and (3.43) through the mounts.
TYPED_TEST(ArmIkTest, RotatedMountsRoundTrip) {
  using T = TypeParam;
  ArmGeometry<T> arm = generated::PrototypeArm<T>();
  arm.mount[kShoulder].R =
      TiltTorsionRotation(Vec3<T>(T(0.3), T(0.2), T(-0.1)));
  arm.mount[kElbow].R = TiltTorsionRotation(Vec3<T>(T(-0.5), T(0.15), T(0.4)));
  arm.mount[kElbow].p += Vec3<T>(T(12), T(-7), T(0));
  arm.mount[kWrist].R = TiltTorsionRotation(Vec3<T>(T(1.0), T(0.1), T(0.2)));
  arm.mount[kWrist].p += Vec3<T>(T(-5), T(9), T(3));
  arm.tool.R = TiltTorsionRotation(Vec3<T>(T(0.2), T(0.3), T(0.6)));
  arm.tool.p = Vec3<T>(T(10), T(-20), T(75));
  for (int k = 0; k < 100; ++k) {
    Mat3<T> r[kModuleCount];
    this->RandomFeasibleRotations(arm, r);
    const RigidTransform<T> pose = ToolPose(arm, r[0], r[1], r[2]);
    for (const bool optimise : {true, false}) {
      ArmIkOptions<T> options;
      options.optimise = optimise;
      options.theta_os2 = T(1.3);
      const ArmIkResult<T> ik = SolveArmIk(arm, pose, options);
      ASSERT_EQ(ik.status, IkStatus::kOk);
      this->ExpectPoseNear(
          ToolPose(arm, ik.rotation[0], ik.rotation[1], ik.rotation[2]), pose);
    }
  }
}

TYPED_TEST(ArmIkTest, UnreachablePoses) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  // |SW| = 600 > 500 (arm straight) and |SW| = 60 < 100 (folded back).
  for (const T sw : {T(600), T(60)}) {
    RigidTransform<T> pose;
    pose.p = Vec3<T>(T(0), T(0), T(72) + sw + T(75));
    EXPECT_EQ(SolveArmIk(arm, pose).status, IkStatus::kUnreachable) << sw;
  }
  // Exactly straight is reachable: alpha = 0 and the home lengths.
  RigidTransform<T> home;
  home.p = Vec3<T>(T(0), T(0), T(72 + 500 + 75));
  const ArmIkResult<T> straight = SolveArmIk(arm, home);
  ASSERT_EQ(straight.status, IkStatus::kOk);
  const T alpha_tol = std::is_same_v<T, float> ? T(2e-3) : T(1e-7);
  EXPECT_NEAR(straight.joints.elbow, T(0), alpha_tol);
  // Non-finite input.
  RigidTransform<T> bad = home;
  bad.p.x() = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(SolveArmIk(arm, bad).status, IkStatus::kUnreachable);
  bad = home;
  bad.R(1, 2) = std::numeric_limits<T>::infinity();
  EXPECT_EQ(SolveArmIk(arm, bad).status, IkStatus::kUnreachable);
  ArmIkOptions<T> nan_angle;
  nan_angle.optimise = false;
  nan_angle.theta_os2 = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(SolveArmIk(arm, home, nan_angle).status, IkStatus::kUnreachable);
}

// The tool pointing back along W->S needs wrist theta = 180 deg - (angle
// between forearm and SW), here about 148 deg > 90 deg, whatever theta_os2.
TYPED_TEST(ArmIkTest, WristBeyondItsLimitIsInfeasible) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  RigidTransform<T> t_ow;
  t_ow.p = arm.mount[kShoulder].p + Vec3<T>(T(0), T(0), T(450));
  t_ow.R = Rx<T>(Pi<T>());
  const ArmIkResult<T> ik = SolveArmIk(arm, t_ow * arm.tool);
  ASSERT_EQ(ik.status, IkStatus::kOk);
  EXPECT_FALSE(ik.feasible);
  EXPECT_TRUE(ik.reasons & kWristLimits) << ik.reasons;
  EXPECT_GT(ik.joints.wrist(1), T(140) * Pi<T>() / T(180));
}

// 100 < |SW| < 195 mm needs |alpha| > 140 deg: reachable, elbow infeasible.
TYPED_TEST(ArmIkTest, ElbowBeyondItsLimitIsInfeasible) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  RigidTransform<T> pose;
  pose.p = Vec3<T>(T(0), T(0), T(72 + 150 + 75));
  const ArmIkResult<T> ik = SolveArmIk(arm, pose);
  ASSERT_EQ(ik.status, IkStatus::kOk);
  EXPECT_FALSE(ik.feasible);
  EXPECT_TRUE(ik.reasons & kElbowLimits) << ik.reasons;
  // (3.37): alpha = pi - acos((300^2 + 200^2 - 150^2) / (2 300 200)).
  const T expected = Pi<T>() - std::acos(T(107500) / T(120000));
  const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-12);
  EXPECT_NEAR(ik.joints.elbow, expected, tol);
}

TYPED_TEST(ArmIkTest, GivenAngleIsKeptAndSamplesAreHonoured) {
  using T = TypeParam;
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const RigidTransform<T> pose = TablePose<T>(kTable31[1]);
  EXPECT_EQ(FixedAngleIk(arm, pose, T(0.25)).theta_os2, T(0.25));
  for (const int samples : {1, 7, 72, 1000}) {
    ArmIkOptions<T> options;
    options.samples = samples;
    const ArmIkResult<T> ik = SolveArmIk(arm, pose, options);
    ASSERT_EQ(ik.status, IkStatus::kOk) << samples;
    this->ExpectPoseNear(
        ToolPose(arm, ik.rotation[0], ik.rotation[1], ik.rotation[2]), pose);
  }
}

TEST(ArmIk, UsesNoHeap) {
  const ArmGeometry<double> arm = generated::PrototypeArm<double>();
  const RigidTransform<double> pose = TablePose<double>(kTable31[2]);
  const ArmGeometry<float> arm_f = arm.Cast<float>();
  const RigidTransform<float> pose_f = pose.Cast<float>();
  test::eigen_assert_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  const ArmIkResult<double> ik = SolveArmIk(arm, pose);
  const ArmIkResult<float> ik_f = SolveArmIk(arm_f, pose_f);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(test::eigen_assert_failures, 0);
  EXPECT_TRUE(ik.feasible && ik_f.feasible);
}

TEST(ArmIk, ReasonTexts) {
  for (const IkReason r : kIkReasons) {
    EXPECT_GT(std::string(ToString(r)).size(), 10u);
    for (const IkReason s : kIkReasons) {
      if (r != s) {
        EXPECT_NE(std::string(ToString(r)), ToString(s));
      }
    }
  }
}

}  // namespace
}  // namespace cdra::core
