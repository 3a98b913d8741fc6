// The computations of the Cortex-M4F check, written once and templated on
// the scalar type: the target runs them in float (app.cc), the build host
// runs them in double to produce the expected values (expect_gen.cc). Every
// header of the core is included here, and the Makefile beside this file
// fails if a new one is not, so the float build instantiates all of it.
#ifndef CDRA_TARGETS_CORTEX_M4_SCENARIOS_H_
#define CDRA_TARGETS_CORTEX_M4_SCENARIOS_H_

#include "cdra/core/arm_fk.h"
#include "cdra/core/arm_geometry.h"
#include "cdra/core/arm_ik.h"
#include "cdra/core/arm_velocity.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/fk_numeric.h"
#include "cdra/core/fk_result.h"
#include "cdra/core/fk_revolute.h"
#include "cdra/core/fk_tetrahedron.h"
#include "cdra/core/gravity.h"
#include "cdra/core/joint_rates.h"
#include "cdra/core/lie.h"
#include "cdra/core/manipulability.h"
#include "cdra/core/module.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/module_joints.h"
#include "cdra/core/null_space.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/rotation.h"
#include "cdra/core/scalar.h"
#include "cdra/core/stiff_tensions.h"
#include "cdra/core/stiffness.h"
#include "cdra/core/tension_closure.h"
#include "cdra/core/tension_distribution.h"
#include "cdra/core/tilt_torsion.h"
#include "cdra/core/types.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::cortex_m4 {

using core::ArmGeometry;
using core::JointVector;
using core::Mat3;
using core::ModuleGeometry;
using core::Vec3;

// Capacity of one scenario's result.
inline constexpr int kMaxOutputs = 128;

template <typename T>
struct Outputs {
  T value[kMaxOutputs];
  int count = 0;
  bool overflow = false;

  void Put(const T& x) {
    if (count < kMaxOutputs) {
      value[count++] = x;
    } else {
      overflow = true;
    }
  }
  template <typename Derived>
  void PutAll(const Eigen::MatrixBase<Derived>& m) {
    for (int j = 0; j < m.cols(); ++j) {
      for (int i = 0; i < m.rows(); ++i) Put(m(i, j));
    }
  }
};

// Joint coordinates: (alpha) or (phi, theta, sigma), given in degrees so the
// poses below read like the thesis's tables.
template <typename T>
inline JointVector<T> Joints(const ModuleGeometry<T>& g, int a, int b = 0,
                             int c = 0) {
  const T to_rad = core::Pi<T>() / T(180);
  JointVector<T> q(g.dof());
  q(0) = T(a) * to_rad;
  if (g.dof() == 3) {
    q(1) = T(b) * to_rad;
    q(2) = T(c) * to_rad;
  }
  return q;
}

// One non-home pose per module, well inside the joint limits and
// tension-closed.
template <typename T>
inline JointVector<T> PosedJoints(const ArmGeometry<T>& arm, int module) {
  const ModuleGeometry<T>& g = arm.module[module];
  switch (module) {
    case core::kShoulder:
      return Joints(g, 30, 40, -20);
    case core::kElbow:
      return Joints(g, 60);
    default:
      return Joints(g, -50, 35, 15);
  }
}

// The prototype's cable lengths at the home pose (3.13), all 14 cables.
template <typename T>
void HomeCableLengths(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (const ModuleGeometry<T>& g : arm.module) {
    out.PutAll(core::CableLengths(g, Mat3<T>(Mat3<T>::Identity())));
  }
}

// Cable lengths at a posed configuration of every module.
template <typename T>
void PosedCableLengths(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    out.PutAll(
        core::CableLengths(g, core::ModuleRotation(g, PosedJoints(arm, k))));
  }
}

// The structure matrix (4.1) and the Jacobian rate (3.22) of the posed
// shoulder.
template <typename T>
void ShoulderFirstOrder(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const ModuleGeometry<T>& g = arm.module[core::kShoulder];
  const auto s = core::ComputeCables(
      g, core::ModuleRotation(g, PosedJoints(arm, core::kShoulder)));
  out.PutAll(core::Structure(g, s));
  out.PutAll(core::JacobianRate(g, s, Vec3<T>(T(0.1), T(-0.2), T(0.3))));
}

// Tension-closure verdicts (§4.3.3) at the home and the posed configuration
// of every module, and at two poses well inside regions that are not
// tension-closed: the elbow at alpha = -20 deg (both columns of one sign) and
// the shoulder twisted by sigma = 90 deg.
template <typename T>
void ClosureVerdicts(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const auto verdict = [&out](const ModuleGeometry<T>& g, const Mat3<T>& r) {
    const auto s = core::ComputeCables(g, r);
    out.Put(T(static_cast<int>(core::TensionClosure(core::Structure(g, s)))));
  };
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    verdict(g, Mat3<T>::Identity());
    verdict(g, core::ModuleRotation(g, PosedJoints(arm, k)));
  }
  const ModuleGeometry<T>& elbow = arm.module[core::kElbow];
  verdict(elbow, core::ModuleRotation(elbow, Joints(elbow, -20)));
  const ModuleGeometry<T>& shoulder = arm.module[core::kShoulder];
  verdict(shoulder, core::ModuleRotation(shoulder, Joints(shoulder, 0, 0, 90)));
}

// The tool pose (3.35) at the posed configuration, and the smallest
// rotation between two directions (3.40).
template <typename T>
void ToolPoseAndRotations(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  Mat3<T> r[core::kModuleCount];
  for (int k = 0; k < core::kModuleCount; ++k) {
    r[k] = core::ModuleRotation(arm.module[k], PosedJoints(arm, k));
  }
  const core::RigidTransform<T> pose =
      core::ToolPose(arm, r[core::kShoulder], r[core::kElbow], r[core::kWrist]);
  out.PutAll(pose.Matrix().template topRows<3>());
  out.PutAll(core::SmallestRotation(Vec3<T>(T(0), T(0), T(1)),
                                    Vec3<T>(T(1), T(2), T(2))));
}

// Puts a module FK's status, how far its pose is from the true one (the
// largest platform-point displacement, mm), its residual over all cables and
// the joint coordinates it recovers (3.23). Displacement and residual are ~0
// in double, so the float run must keep them within the scenario's
// tolerance: the FK round trip holds in float.
template <typename T>
void PutFkRoundTrip(const ModuleGeometry<T>& g, const Mat3<T>& truth,
                    const core::ModuleFkResult<T>& fk, Outputs<T>& out) {
  out.Put(T(static_cast<int>(fk.status)));
  const core::CablePoints<T> moved = (fk.rotation - truth) * g.platform;
  out.Put(moved.colwise().norm().maxCoeff());
  out.Put(fk.residual);
  out.PutAll(core::ModuleJoints(g, fk.rotation));
}

// Elbow FK (3.14-3.18) from the IK lengths (3.13) across its range.
template <typename T>
void ElbowFkRoundTrip(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const ModuleGeometry<T>& g = arm.module[core::kElbow];
  for (const int alpha : {0, 35, 90, 140}) {
    const Mat3<T> r = core::ModuleRotation(g, Joints(g, alpha));
    PutFkRoundTrip(g, r, core::SolveRevoluteFk(g, core::CableLengths(g, r)),
                   out);
  }
}

// Tetrahedron FK (3.24-3.30) of the shoulder and the wrist at their posed
// configurations and at two more within the limits (none at theta = 0, where
// phi is undefined and the recovered angles would differ in rounding only).
template <typename T>
void SphericalFkRoundTrip(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (const int k : {core::kShoulder, core::kWrist}) {
    const ModuleGeometry<T>& g = arm.module[k];
    const JointVector<T> poses[] = {PosedJoints(arm, k), Joints(g, 120, 60, 45),
                                    Joints(g, -150, 80, -70)};
    for (const JointVector<T>& q : poses) {
      const Mat3<T> r = core::ModuleRotation(g, q);
      PutFkRoundTrip(
          g, r, core::SolveTetrahedronFk(g, core::CableLengths(g, r)), out);
    }
  }
}

// Tilt-&-Torsion both ways (3.23), including theta = 0, and the rate maps
// E, S (3.31-3.32) and the acceleration maps (3.33-3.34) at one pose.
template <typename T>
void TiltTorsionMaps(Outputs<T>& out) {
  const T to_rad = core::Pi<T>() / T(180);
  const Vec3<T> q = Vec3<T>(T(30), T(40), T(-20)) * to_rad;
  out.PutAll(core::TiltTorsionAngles(core::TiltTorsionRotation(q)));
  const Vec3<T> twist(T(0), T(0), T(25) * to_rad);
  out.PutAll(core::TiltTorsionAngles(core::TiltTorsionRotation(twist)));
  out.PutAll(core::TiltTorsionE(q));
  out.PutAll(core::TiltTorsionS(q));
  const Vec3<T> rate(T(0.3), T(-0.2), T(0.5));
  const Vec3<T> accel(T(-1), T(2), T(0.5));
  out.PutAll(core::TiltTorsionAngularAcceleration(q, rate, accel));
  out.PutAll(core::TiltTorsionAngleAccelerations(q, rate, accel));
}

// SE(3)/se(3) (3.1-3.10): exp and log both ways (also near a half turn and
// near zero, where the series take over), Ad, ad and the Lie bracket.
template <typename T>
void LieMaps(Outputs<T>& out) {
  core::Vec6<T> x;
  x << T(10), T(-20), T(30), T(0.4), T(-0.5), T(0.6);
  core::Vec6<T> y;
  y << T(-5), T(15), T(2), T(-0.1), T(0.7), T(0.2);
  const core::RigidTransform<T> g = core::ExpSe3(x);
  out.PutAll(g.Matrix().template topRows<3>());
  out.PutAll(core::LogSe3(g));
  out.PutAll(core::LogSo3(core::ExpSo3(Vec3<T>(T(0), T(3.1), T(0.02)))));
  out.PutAll(core::LogSo3(core::ExpSo3(Vec3<T>(T(1e-4), T(-2e-4), T(0)))));
  out.PutAll(core::Adjoint(g) * y);
  out.PutAll(core::TwistAdjoint(x) * y);
  out.PutAll(core::LieBracket(x, y));
  out.PutAll(core::VeeSe3(core::HatSe3(y)));
}

// The FK dispatch (module_fk.h) at every module's posed configuration, the
// Levenberg-Marquardt FK of the shoulder started 0.2 rad away from the
// truth, and the arm FK (3.35) with its tool-position error (mm).
template <typename T>
void ModuleAndArmFk(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  core::CableVector<T> lengths[core::kModuleCount];
  Mat3<T> truth[core::kModuleCount];
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    truth[k] = core::ModuleRotation(g, PosedJoints(arm, k));
    lengths[k] = core::CableLengths(g, truth[k]);
    PutFkRoundTrip(g, truth[k], core::SolveModuleFk(g, lengths[k], truth[k]),
                   out);
  }
  const ModuleGeometry<T>& shoulder = arm.module[core::kShoulder];
  const Mat3<T> guess =
      core::ExpSo3(Vec3<T>(T(0.1), T(-0.1), T(0.12))) * truth[core::kShoulder];
  PutFkRoundTrip(
      shoulder, truth[core::kShoulder],
      core::SolveNumericFk(shoulder, lengths[core::kShoulder], guess), out);
  const core::ArmFkResult<T> fk = core::SolveArmFk(arm, lengths);
  const core::RigidTransform<T> tool = core::ToolPose(
      arm, truth[core::kShoulder], truth[core::kElbow], truth[core::kWrist]);
  out.Put(T(static_cast<int>(fk.status)));
  out.Put((fk.tool_pose.p - tool.p).norm());
  out.Put(fk.residual);
  out.Put(T(fk.tension_closed ? 1 : 0));
}

// Statics at every module's posed configuration: manipulability (3.42), the
// null space (4.7-4.8), the tensions of (4.6) for a wrench and a
// pretension, stiffness K (4.12, k' = 1) and SCI (§4.6.2).
template <typename T>
void Statics(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    const auto s =
        core::ComputeCables(g, core::ModuleRotation(g, PosedJoints(arm, k)));
    const core::StructureMatrix<T> a = core::Structure(g, s);
    out.Put(core::Manipulability(g, s));
    out.PutAll(core::NullSpace(a));
    core::WrenchVector<T> w(g.dof());
    w.setConstant(T(100));
    out.PutAll(core::ParticularTension(a, w));
    const core::CableVector<T> z =
        core::CableVector<T>::Constant(g.cables(), T(10));
    out.PutAll(core::HomogeneousTension(a, z));
    const core::StiffnessMatrix<T> stiffness = core::Stiffness(g, s, T(1));
    out.PutAll(stiffness);
    out.Put(core::StiffnessConditionIndex(stiffness));
  }
}

// The tool pose (3.35) of every module at its posed configuration.
template <typename T>
core::RigidTransform<T> PosedToolPose(const ArmGeometry<T>& arm,
                                      Mat3<T> (&rotation)[core::kModuleCount]) {
  for (int k = 0; k < core::kModuleCount; ++k) {
    rotation[k] = core::ModuleRotation(arm.module[k], PosedJoints(arm, k));
  }
  return core::ToolPose(arm, rotation[core::kShoulder], rotation[core::kElbow],
                        rotation[core::kWrist]);
}

// The arm IK (3.36-3.43) of the posed tool pose at a given theta_os2: its
// joints and all 14 lengths, and the IK -> FK round trip of the tool pose
// (position error, mm, and orientation error).
template <typename T>
void ArmIkRoundTrip(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  Mat3<T> rotation[core::kModuleCount];
  const core::RigidTransform<T> target = PosedToolPose(arm, rotation);
  core::ArmIkOptions<T> options;
  options.optimise = false;
  options.theta_os2 = T(1.2);
  const core::ArmIkResult<T> ik = core::SolveArmIk(arm, target, options);
  out.Put(T(static_cast<int>(ik.status)));
  out.PutAll(ik.joints.shoulder);
  out.Put(ik.joints.elbow);
  out.PutAll(ik.joints.wrist);
  for (const core::CableVector<T>& l : ik.lengths) out.PutAll(l);
  const core::ArmFkResult<T> fk = core::SolveArmFk(arm, ik.lengths);
  out.Put((fk.tool_pose.p - target.p).norm());
  out.Put((fk.tool_pose.R - target.R).norm());
  out.Put(fk.residual);
}

// The arm IK choosing theta_os2 by (3.42): the angle, the shoulder m_J, the
// verdict and its reasons. m_J is flat at its maximum, so the angle found in
// float may differ from double's by more than m_J does.
template <typename T>
void ArmIkOptimised(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  Mat3<T> rotation[core::kModuleCount];
  const core::ArmIkResult<T> ik =
      core::SolveArmIk(arm, PosedToolPose(arm, rotation));
  out.Put(T(static_cast<int>(ik.status)));
  out.Put(ik.theta_os2);
  out.Put(ik.manipulability);
  out.Put(T(ik.feasible ? 1 : 0));
  out.Put(T(static_cast<int>(ik.reasons)));
}

// Velocity and acceleration maps (3.44-3.47, App. B) at the posed
// configuration: spooling rates and accelerations of given module angular
// velocities and accelerations, back to them, the same from joint rates
// (joint_rates.h), and the tool's spatial twist and acceleration.
template <typename T>
void VelocityMaps(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  Mat3<T> rotation[core::kModuleCount];
  PosedToolPose(arm, rotation);
  core::CableVector<T> l_dot[core::kModuleCount];
  core::CableVector<T> l_ddot[core::kModuleCount];
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    const core::CableState<T> s = core::ComputeCables(g, rotation[k]);
    const Vec3<T> omega = g.dof() == 1 ? Vec3<T>(T(0), T(0.4), T(0))
                                       : Vec3<T>(T(0.3), T(-0.2), T(0.5));
    const Vec3<T> omega_dot = g.dof() == 1 ? Vec3<T>(T(0), T(-1), T(0))
                                           : Vec3<T>(T(1), T(0.5), T(-2));
    l_dot[k] = core::CableRates(g, s, omega);
    l_ddot[k] = core::CableAccelerations(g, s, omega, omega_dot);
    out.PutAll(core::ModuleAngularVelocity(g, s, l_dot[k]));
    out.PutAll(core::ModuleAngularAcceleration(g, s, omega, l_ddot[k]));
    // The same maps from joint rates (3.31, 3.33): what the setpoints feed.
    const core::JointVector<T> q = core::ModuleJoints(g, rotation[k]);
    const core::JointVector<T> q_dot =
        core::JointVector<T>::Constant(g.dof(), T(0.2));
    const core::JointVector<T> q_ddot =
        core::JointVector<T>::Constant(g.dof(), T(-0.5));
    out.PutAll(core::JointCableRates(g, s, q, q_dot));
    out.PutAll(core::JointCableAccelerations(g, s, q, q_dot, q_ddot));
  }
  out.PutAll(core::ToolTwist(arm, rotation, l_dot));
  out.PutAll(core::ToolAcceleration(arm, rotation, l_dot, l_ddot));
}

// The exact minimum-norm tensions of the hybrid law (§5.3.1) for the posed
// shoulder, elbow and wrist under a load moment (N mm), cables within
// [5, 200] N: the status, the number of cables on a bound and the tensions.
template <typename T>
void OptimalTensionScenario(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const T moments[3][3] = {{T(500), T(-800), T(300)},
                           {T(1000), T(0), T(0)},
                           {T(-200), T(400), T(150)}};
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ModuleGeometry<T>& g = arm.module[k];
    const auto s =
        core::ComputeCables(g, core::ModuleRotation(g, PosedJoints(arm, k)));
    const core::StructureMatrix<T> A = core::Structure(g, s);
    core::WrenchVector<T> d(A.rows());
    for (int i = 0; i < A.rows(); ++i) d(i) = moments[k][i];
    const core::TensionSolution<T> t =
        core::MinimumNormTensions(A, d, T(5), T(200));
    out.Put(T(static_cast<int>(t.status)));
    out.Put(T(t.active));
    out.PutAll(t.tensions);
    // The hybrid law's position cables there and their conditioning.
    const core::PositionCableChoice choice = core::BestPositionCables(A);
    out.Put(T(choice.mask));
    out.Put(T(choice.conditioning));
  }
}

// A stiffness target (stiff_tensions.h) on the posed shoulder under a load,
// with a soft cable (k' = 500 N, where the tensions count): the target is
// the stiffness the optimum has at a 40 N level; the level found, whether
// it was met, the stiffness and the tensions.
template <typename T>
void StiffTensionScenario(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  const ModuleGeometry<T>& g = arm.module[core::kShoulder];
  const auto s = core::ComputeCables(
      g, core::ModuleRotation(g, PosedJoints(arm, core::kShoulder)));
  const core::StructureMatrix<T> A = core::Structure(g, s);
  const core::WrenchVector<T> d = Vec3<T>(T(300), T(-200), T(100));
  const T k_prime(500);
  const core::TensionSolution<T> at_40 =
      core::MinimumNormTensions(A, d, T(40), T(200));
  const T target = core::MinimumStiffness(
      core::Stiffness(A, s.length, k_prime, at_40.tensions));
  const core::StiffTensions<T> r = core::TensionsForStiffness(
      A, d, s.length, k_prime, T(24.5), T(200), target);
  out.Put(T(r.target_met ? 1 : 0));
  out.Put(r.level);
  out.Put(r.stiffness);
  out.PutAll(r.solution.tensions);
}

// The known moments of gravity and a 2 kg payload (gravity.h) at a bent
// pose, and the potential energy there.
template <typename T>
void KnownMomentScenario(Outputs<T>& out) {
  const ArmGeometry<T> arm = generated::PrototypeArm<T>();
  core::ArmJoints<T> q;
  q.shoulder = Vec3<T>(T(0.5), T(0.9), T(-0.2));
  q.elbow = T(0.7);
  q.wrist = Vec3<T>(T(-0.6), T(0.5), T(0.3));
  const core::GravityMoments<T> m = core::KnownMoments(arm, q, T(2));
  for (int k = 0; k < core::kModuleCount; ++k) out.PutAll(m.d[k]);
  out.Put(core::PotentialEnergy(arm, q, T(2)));
}

template <typename T>
struct Scenario {
  const char* name;
  void (*run)(Outputs<T>&);
  // Allowed |float - double| is atol + rtol * |double|.
  float atol;
  float rtol;
};

template <typename T>
inline constexpr Scenario<T> kScenarios[] = {
    {"home cable lengths (mm)", &HomeCableLengths<T>, 1e-3f, 1e-5f},
    {"posed cable lengths (mm)", &PosedCableLengths<T>, 1e-3f, 1e-5f},
    {"shoulder A and dJ/dt", &ShoulderFirstOrder<T>, 1e-3f, 1e-4f},
    {"tension-closure verdicts", &ClosureVerdicts<T>, 0.0f, 0.0f},
    {"tool pose, smallest rotation", &ToolPoseAndRotations<T>, 1e-3f, 1e-5f},
    {"elbow FK round trip", &ElbowFkRoundTrip<T>, 1e-3f, 0.0f},
    {"shoulder and wrist FK round trip", &SphericalFkRoundTrip<T>, 1e-3f, 0.0f},
    {"tilt-and-torsion maps", &TiltTorsionMaps<T>, 1e-4f, 1e-4f},
    {"SE(3) exp, log, Ad, ad", &LieMaps<T>, 1e-4f, 1e-4f},
    {"module, numeric and arm FK", &ModuleAndArmFk<T>, 1e-3f, 0.0f},
    {"statics: m_J, null space, K, SCI", &Statics<T>, 1e-4f, 1e-4f},
    {"arm IK -> FK round trip", &ArmIkRoundTrip<T>, 1e-3f, 1e-5f},
    {"arm IK optimising theta_os2", &ArmIkOptimised<T>, 2e-2f, 1e-3f},
    {"velocity and acceleration maps", &VelocityMaps<T>, 1e-3f, 1e-4f},
    {"optimal tensions, position cables (5.1-5.2)", &OptimalTensionScenario<T>,
     1e-2f, 1e-4f},
    {"known moments of gravity and payload", &KnownMomentScenario<T>, 1e-2f,
     1e-4f},
    // One bisection step is 0.043 N: float may stop one step off.
    {"tensions for a stiffness target", &StiffTensionScenario<T>, 0.1f, 1e-3f},
};

template <typename T>
inline constexpr int kScenarioCount =
    static_cast<int>(sizeof(kScenarios<T>) / sizeof(kScenarios<T>[0]));

}  // namespace cdra::cortex_m4

#endif  // CDRA_TARGETS_CORTEX_M4_SCENARIOS_H_
