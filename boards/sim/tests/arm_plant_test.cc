// The coupled arm's plant (--arm): the frames of the chain (3.35) against
// the core's ToolPose, the gravity moments against the statics worked by
// hand for planar and twisted poses, a still platform accelerating by that
// moment, the joint stops, and the drives' current limit and saturation.
#include "arm_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "arm_gravity.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/lie.h"
#include "cdra/generated/prototype_arm.h"
#include "drive.h"
#include "joint_stop.h"
#include "module_plant.h"

namespace cdra::sim {
namespace {

const core::ArmGeometry<double> kArm = generated::PrototypeArm<double>();

Eigen::Matrix3d Ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The prototype's chain with known masses on the links' axes (the links are
// along z at home, §3.4), gravity along -z of {O}.
core::ArmGeometry<double> AxialMasses() {
  core::ArmGeometry<double> m = kArm;
  m.link[core::kShoulder] = {0.5, Eigen::Vector3d(0, 0, 150)};
  m.link[core::kElbow] = {0.4, Eigen::Vector3d(0, 0, 100)};
  m.link[core::kWrist] = {0.2, Eigen::Vector3d(0, 0, 40)};
  m.gravity = Eigen::Vector3d(0, 0, -9.81);
  return m;
}

// Base and platform frames of each module in {O} (mm), at rotations r: the
// chain (3.35) written out here, apart from the core's statics, as the
// reference the gravity moments are checked against.
struct ArmFrames {
  std::array<core::RigidTransform<double>, core::kModuleCount> base;
  std::array<core::RigidTransform<double>, core::kModuleCount> platform;
  core::RigidTransform<double> tool;
};

ArmFrames ComputeArmFrames(const core::ArmGeometry<double>& arm_mm,
                           const ModuleRotations& r) {
  using X = core::RigidTransform<double>;
  ArmFrames f;
  X previous;  // {O}
  for (int k = 0; k < core::kModuleCount; ++k) {
    f.base[k] = previous * arm_mm.mount[k];
    f.platform[k] = f.base[k] * X::Rotation(r[k]);
    previous = f.platform[k];
  }
  f.tool = previous * arm_mm.tool;
  return f;
}

TEST(ArmGravityTest, TheFramesComposeToTheCoresToolPose) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ModuleRotations r;
    for (auto& x : r) {
      x = core::ExpSo3<double>(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }
    const ArmFrames f = ComputeArmFrames(kArm, r);
    const core::RigidTransform<double> t =
        core::ToolPose(kArm, r[0], r[1], r[2]);
    EXPECT_LT((f.tool.p - t.p).norm(), 1e-9);
    EXPECT_LT((f.tool.R - t.R).norm(), 1e-12);
    // Each platform frame turns about its base's origin, the joint centre.
    for (int k = 0; k < core::kModuleCount; ++k) {
      EXPECT_LT((f.platform[k].p - f.base[k].p).norm(), 1e-12);
    }
  }
}

// In the x-z plane (shoulder R = Ry(theta), elbow Ry(alpha), wrist Ry(beta)):
// every moment is about y, M = g sum m_j x_j with x_j each weight's lever arm
// from the joint centre, worked by hand: the links along their axes at the
// summed angles, the joints 300 mm (S to E), 200 mm (E to W) and 75 mm (W to
// the tool tip) apart.
TEST(ArmGravityTest, PlanarPosesGiveTheMomentOfTheWeightsBeyondEachJoint) {
  const core::ArmGeometry<double> m = AxialMasses();
  const double g = 9.81, payload = 2.0;
  const double poses[][3] = {
      {0.4, 0.6, 0.3}, {0.0, 1.2, -0.5}, {1.0, 0.0, 0.0}};
  for (const auto& p : poses) {
    const double a1 = p[0], a2 = p[0] + p[1], a3 = p[0] + p[1] + p[2];
    const double m_u = m.link[0].kg, m_f = m.link[1].kg, m_h = m.link[2].kg;
    // Lever arms (mm) about W, E, S.
    const double hand_w = 40 * std::sin(a3), tool_w = 75 * std::sin(a3);
    const double wrist = g * (m_h * hand_w + payload * tool_w);
    const double w_from_e = 200 * std::sin(a2);
    const double elbow =
        g * (m_f * 100 * std::sin(a2) + m_h * (w_from_e + hand_w) +
             payload * (w_from_e + tool_w));
    const double e_from_s = 300 * std::sin(a1);
    const double shoulder =
        g * (m_u * 150 * std::sin(a1) + m_f * (e_from_s + 100 * std::sin(a2)) +
             m_h * (e_from_s + w_from_e + hand_w) +
             payload * (e_from_s + w_from_e + tool_w));
    const ModuleMoments got =
        GravityMoments(m, payload, {Ry(p[0]), Ry(p[1]), Ry(p[2])});
    // Each in its own base axes: about its y, which stays y in this plane.
    const double want[] = {shoulder, elbow, wrist};
    for (int k = 0; k < core::kModuleCount; ++k) {
      EXPECT_NEAR(got[k].y(), 1e-3 * want[k], 1e-9) << "module " << k;
      EXPECT_NEAR(got[k].x(), 0.0, 1e-9);
      EXPECT_NEAR(got[k].z(), 0.0, 1e-9);
    }
  }
}

// The shoulder twisted about its axis by 0.7 rad: the elbow's base turns with
// it, so the elbow still feels its planar moment about its own y, while the
// shoulder feels the same moment about the turned axis Rz(0.7) y; the twist
// itself costs nothing (every centre of mass on the z axis).
TEST(ArmGravityTest, ATwistedShoulderTurnsTheMomentWithIt) {
  const core::ArmGeometry<double> m = AxialMasses();
  const double twist = 0.7, alpha = 0.5, payload = 1.0;
  const ModuleMoments planar =
      GravityMoments(m, payload, {Ry(0), Ry(alpha), Ry(0)});
  const ModuleMoments twisted =
      GravityMoments(m, payload, {Rz(twist), Ry(alpha), Ry(0)});
  EXPECT_LT((twisted[core::kElbow] - planar[core::kElbow]).norm(), 1e-12);
  const Eigen::Vector3d turned = Rz(twist) * planar[core::kShoulder];
  EXPECT_LT((twisted[core::kShoulder] - turned).norm(), 1e-12);
  EXPECT_NEAR(planar[core::kShoulder].y(), planar[core::kElbow].y(), 1e-12)
      << "the upper arm vertical: the shoulder carries the elbow's moment";
  // The wrist, at home on a tilted forearm, carries the hand and payload:
  // lever arms 40 and 75 mm at alpha.
  EXPECT_NEAR(twisted[core::kWrist].y(),
              9.81e-3 * (0.2 * 40 + payload * 75) * std::sin(alpha), 1e-12);
}

TEST(ArmGravityTest, ThePayloadAddsLinearly) {
  const core::ArmGeometry<double> m = AxialMasses();
  const ModuleRotations r = {Ry(0.3) * Rz(0.2), Ry(0.8), Rz(-0.4) * Ry(0.5)};
  const ModuleMoments none = GravityMoments(m, 0.0, r);
  const ModuleMoments one = GravityMoments(m, 1.0, r);
  const ModuleMoments five = GravityMoments(m, 5.0, r);
  const ArmFrames f = ComputeArmFrames(m, r);
  for (int k = 0; k < core::kModuleCount; ++k) {
    EXPECT_LT(((five[k] - none[k]) - 5.0 * (one[k] - none[k])).norm(), 1e-12);
    // One kg at the tool tip: (p_tool - o_k) x m g, in base axes.
    const Eigen::Vector3d lever = 1e-3 * (f.tool.p - f.base[k].p);
    const Eigen::Vector3d want =
        f.base[k].R.transpose() * lever.cross(m.gravity);
    EXPECT_LT(((one[k] - none[k]) - want).norm(), 1e-12);
  }
}

// Three module plants at rest at a pose, their cables just taut (zero
// tension), drives off: in the first step only gravity acts, so each
// platform's angular velocity after it is dt I^-1 M (damping implicit).
TEST(ArmPlantTest, AStillPlatformAcceleratesByItsGravityMoment) {
  const core::ArmGeometry<double> m = AxialMasses();
  const std::vector<double> start[] = {{0.0, 0.4, 0.0}, {0.6}, {0.0, 0.3, 0.0}};
  std::vector<ModulePlant> plants;
  plants.reserve(core::kModuleCount);
  for (int k = 0; k < core::kModuleCount; ++k) {
    PlantParams p;
    p.platform = DefaultPlatform(k);
    p.start_joints = start[k];
    plants.emplace_back(kArm.module[k], p);
  }
  ArmPlant arm(m, {&plants[0], &plants[1], &plants[2]});
  arm.set_payload_kg(3.0);
  arm.ApplyGravity();
  const ModuleMoments want = GravityMoments(m, 3.0, arm.rotations());
  for (auto& p : plants) p.Step();
  const double dt = 1e-4;
  for (int k = 0; k < core::kModuleCount; ++k) {
    const PlatformParams pp = DefaultPlatform(k);
    // In the x-z plane (phi = 0): about y, a principal axis in both frames.
    const double i = pp.inertia_kg_m2.y();
    const double w = dt * want[k].y() / i / (1.0 + dt * pp.damping_nm_s / i);
    EXPECT_GT(std::fabs(want[k].y()), 0.1) << "module " << k;
    EXPECT_NEAR(plants[k].platform().angular_velocity().y(), w,
                1e-9 * std::fabs(w) + 1e-12)
        << "module " << k;
    EXPECT_EQ(plants[k].gravity_moment(), want[k]);
  }
  // The tool pose is the core's of the true rotations.
  const core::RigidTransform<double> t = arm.ToolPose();
  const ModuleRotations r = arm.rotations();
  EXPECT_LT((t.p - core::ToolPose(kArm, r[0], r[1], r[2]).p).norm(), 1e-12);
}

// --- Joint stops
// ---------------------------------------------------------------

TEST(JointStopTest, RevoluteStopPushesBackBeyondALimitAndNeverPulls) {
  const core::ModuleGeometry<double>& g = kArm.module[core::kElbow];
  const JointStopParams p;
  const Eigen::Vector3d inertia(0.01, 0.01, 0.002);
  const double upper = g.limits.upper(0), k = 0.01 * 300.0 * 300.0;
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  EXPECT_EQ(JointStopMoment(g, p, inertia, Ry(upper - 0.01), still),
            Eigen::Vector3d::Zero());
  const Eigen::Vector3d m =
      JointStopMoment(g, p, inertia, Ry(upper + 0.01), still);
  EXPECT_NEAR(m.y(), -k * 0.01, 1e-9);
  // Leaving the stop fast: the damper would pull, the contact does not.
  EXPECT_EQ(JointStopMoment(g, p, inertia, Ry(upper + 0.001),
                            Eigen::Vector3d(0, -10.0, 0)),
            Eigen::Vector3d::Zero());
  // Below the lower limit (alpha = 0) it pushes up.
  EXPECT_GT(JointStopMoment(g, p, inertia, Ry(-0.02), still).y(), 0.0);
  JointStopParams off;
  off.enabled = false;
  EXPECT_EQ(JointStopMoment(g, off, inertia, Ry(upper + 0.1), still),
            Eigen::Vector3d::Zero());
}

// Beyond the twist limit the stop's moment works on sigma alone: no
// component along the tilt axis (theta) nor along z - z_p (phi), §3.3.1.
TEST(JointStopTest, SphericalStopsWorkOnTheirOwnCoordinateOnly) {
  const core::ModuleGeometry<double>& g = kArm.module[core::kWrist];
  const JointStopParams p;
  const Eigen::Vector3d inertia(0.002, 0.002, 0.001);
  const double phi = 0.4, theta = 0.5, sigma = g.limits.upper(2) + 0.02;
  const Eigen::Matrix3d r = core::ModuleRotation(
      g, (core::JointVector<double>(3) << phi, theta, sigma).finished());
  const Eigen::Vector3d m =
      JointStopMoment(g, p, inertia, r, Eigen::Vector3d::Zero());
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), zp = r.col(2);
  const Eigen::Vector3d a = z.cross(zp).normalized();
  EXPECT_NEAR(m.dot(a), 0.0, 1e-12);
  EXPECT_NEAR(m.dot(z - zp), 0.0, 1e-12);
  EXPECT_NEAR(m.dot(zp), -0.001 * 300.0 * 300.0 * 0.02, 1e-9);
  // Tilted past theta's limit: a moment about the tilt axis only, pushing
  // theta down.
  const Eigen::Matrix3d tilted = core::ModuleRotation(
      g, (core::JointVector<double>(3) << phi, g.limits.upper(1) + 0.01, 0.1)
             .finished());
  const Eigen::Vector3d mt =
      JointStopMoment(g, p, inertia, tilted, Eigen::Vector3d::Zero());
  const Eigen::Vector3d at =
      z.cross(Eigen::Vector3d(tilted.col(2))).normalized();
  EXPECT_NEAR(mt.dot(at), -0.002 * 300.0 * 300.0 * 0.01, 1e-9);
  EXPECT_NEAR((mt - mt.dot(at) * at).norm(), 0.0, 1e-12);
}

// An elbow started past its upper limit, drives off and no gravity: the
// stop pushes it back inside (its mode, 300 rad/s, takes about 5 ms) and it
// never goes further out.
TEST(JointStopTest, ThePlantComesBackInsideTheLimit) {
  PlantParams p;
  p.platform = DefaultPlatform(core::kElbow);
  const double upper = kArm.module[core::kElbow].limits.upper(0);
  p.start_joints = {upper + 0.05};
  ModulePlant plant(kArm.module[core::kElbow], p);
  double highest = 0.0;
  for (int s = 0; s < 200; ++s) {  // 20 ms
    plant.Step();
    highest = std::max(highest, plant.joints()(0));
  }
  EXPECT_LE(highest, upper + 0.05 + 1e-9);
  EXPECT_LT(plant.joints()(0), upper);
}

// --- Drives
// -----------------------------------------------------------------------

TEST(DriveTest, TheCurrentLimitAndTheSaturationClipTheCommand) {
  DriveParams d;
  d.torque_constant_nm_per_a = 0.05;
  d.current_limit_a = 8.0;  // 0.4 N m
  d.torque_limit_nm = 0.6;
  EXPECT_DOUBLE_EQ(DriveTorque(d, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(DriveTorque(d, 0.5), 0.4);  // the amplifier's limit
  EXPECT_DOUBLE_EQ(DriveTorque(d, -0.9), -0.4);
  d.current_limit_a = 20.0;                    // 1.0 N m
  EXPECT_DOUBLE_EQ(DriveTorque(d, 0.9), 0.6);  // the motor's saturation
  EXPECT_DOUBLE_EQ(DriveTorque(d, -0.9), -0.6);
  // The defaults leave the 0.625 N m of 250 N (10 mm drum, 4:1) untouched.
  EXPECT_DOUBLE_EQ(DriveTorque(DriveParams{}, 0.625), 0.625);
}

TEST(DriveTest, ThePlantsMotorsTurnByTheClippedTorque) {
  PlantParams p;
  p.drive.torque_limit_nm = 0.1;
  ModulePlant plant(kArm.module[core::kElbow], p);
  plant.SetTorque(0, 0.5);
  EXPECT_DOUBLE_EQ(plant.torque(0), 0.5);
  EXPECT_DOUBLE_EQ(plant.applied_torque(0), 0.1);
  plant.Step();
  // The first step: only the command (cable at zero tension), friction
  // implicit.
  const MotorParams mp;
  const double dt = 1e-4, j = mp.rotor_inertia_kg_m2;
  EXPECT_NEAR(plant.motor(0).velocity(),
              dt * 0.1 / j / (1.0 + dt * mp.viscous_friction_nm_s / j), 1e-9);
}

}  // namespace
}  // namespace cdra::sim
