// The plant of one module controller: per cable a motor (torque input)
// driving a drum through the belt, an elastic cable that only pulls, and
// the platform turning about the joint under the cables' moment M = A t
// (4.1), A the structure matrix of the core (cable_kinematics.h). The
// geometry is the TRUE one (boards/sim/README.md, --truth), which the
// firmware never sees: it keeps its own nominal parameters.
//
// Power-on state: the platform at rest at `start_joints` (default the home
// pose R = I, §5.2.5a), every cable exactly taut there (zero tension). The
// motor angles, and so the encoder counts, are those of that pose: 0 at
// home. They are absolute (encoder.h), so a power cycle keeps them.
//
// The homing clamps (§5.2.5a, `homing_clamps`): a stiff, damped fixture that
// holds a spherical module's tilt at theta = 0 but leaves its twist sigma
// free (the clamps "cannot ensure" the twist), and the elbow's hard stop at
// alpha = 0 (it only pushes alpha up).
//
// The joint stops (joint_stop.h) at the geometry's joint limits, the drives'
// current limit and torque saturation (drive.h), and the gravity moment on
// the platform that the coupled arm sets (arm_plant.h; zero alone).
//
// One Step advances everything by the fixed step with semi-implicit Euler:
// tensions from the state at the start of the step, then every velocity,
// then every position. The tension sensors are sampled with those
// tensions, the encoders read the positions after the step.
#ifndef CDRA_BOARDS_SIM_MODULE_PLANT_H_
#define CDRA_BOARDS_SIM_MODULE_PLANT_H_

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "cable.h"
#include "cdra/core/module.h"
#include "cdra/core/types.h"
#include "drive.h"
#include "encoder.h"
#include "joint_stop.h"
#include "motor.h"
#include "platform.h"
#include "tension_sensor.h"
#include "transmission.h"

namespace cdra::sim {

struct PlantParams {
  MotorParams motor;
  DriveParams drive;
  Transmission transmission;
  Encoder encoder;
  CableParams cable;
  PlatformParams platform;
  // One per cable; missing entries take the default sensor.
  std::vector<TensionSensorParams> sensors;
  // 100 us: 22 % of the stability limit 2 / omega of semi-implicit Euler
  // at the stiffest mode of the default modules (a wrist cable of 100 mm
  // against the wrist platform, about 2200 rad/s), and ten plant steps per
  // 1 kHz firmware step.
  uint32_t step_us = 100;
  uint32_t seed = 1;  // of the sensor noise
  // alpha, or (phi, theta, sigma) at power-on (rad); empty: home.
  std::vector<double> start_joints;
  bool homing_clamps = false;
  JointStopParams joint_stops;
};

// Default platform inertias and damping of the prototype's modules (no
// values in the thesis: a light upper arm, forearm and hand, without
// gravity). index: core::ModuleIndex.
PlatformParams DefaultPlatform(int module_index);

class ModulePlant {
 public:
  // `geometry_mm`: points in mm relative to the joint centre (module.h).
  ModulePlant(const core::ModuleGeometry<double>& geometry_mm,
              const PlantParams& params);

  int cables() const { return static_cast<int>(motors_.size()); }
  const core::ModuleGeometry<double>& geometry_mm() const {
    return geometry_mm_;
  }

  // The drive's torque command of cable i (N m at the motor), held until
  // the next command; the motor produces DriveTorque of it (drive.h).
  void SetTorque(int cable, double torque_nm) {
    command_[cable] = torque_nm;
    applied_[cable] = DriveTorque(params_.drive, torque_nm);
  }
  double torque(int cable) const { return command_[cable]; }
  double applied_torque(int cable) const { return applied_[cable]; }

  // The gravity moment on the platform (N m, base axes, about the joint
  // centre), held until the next call: the coupled arm's (arm_plant.h).
  void SetGravityMoment(const Eigen::Vector3d& m) { gravity_ = m; }
  const Eigen::Vector3d& gravity_moment() const { return gravity_; }

  void Step();
  uint64_t time_us() const { return time_us_; }
  uint32_t step_us() const { return params_.step_us; }

  int32_t EncoderCounts(int cable) const;
  float SensorReading(int cable) const { return reading_[cable]; }
  // The tension of the last step (N).
  double tension(int cable) const { return tension_[cable]; }
  // Path length between the attachment points now (mm).
  double length_mm(int cable) const;
  // Free (unstretched) cable length now (mm).
  double free_length_mm(int cable) const;
  // The homing clamps' or hard stop's moment on the platform (N m), zero
  // without them.
  Eigen::Vector3d ClampMoment() const;
  // The joint stops' moment (N m), zero within the limits.
  Eigen::Vector3d StopMoment() const;

  // A test of the lost-cable behaviour (--cut-cable): from now on cable i
  // carries nothing, its drum turning free of load.
  void CutCable(int cable) { cut_[cable] = true; }
  bool cut(int cable) const { return cut_[cable]; }
  // A test of the collision check (--bump-at): an external moment on the
  // platform (N m, base axes; for the elbow only its y part acts), held
  // until changed.
  void set_external_moment(const Eigen::Vector3d& nm) { external_ = nm; }
  const Eigen::Vector3d& external_moment() const { return external_; }

  Eigen::Matrix3d rotation() const { return platform_.rotation(); }
  // The true joint coordinates: alpha, or (phi, theta, sigma).
  core::JointVector<double> joints() const;
  const Platform& platform() const { return platform_; }
  Platform& platform() { return platform_; }
  Motor& motor(int cable) { return motors_[cable]; }

  // Kinetic energy of motors and platform plus the cables' elastic energy
  // (J): constant without friction, damping and commands, up to the
  // integrator's bounded oscillation.
  double Energy() const;

 private:
  // Free length (m) and its rate (m/s) of cable i.
  double FreeLength(int i) const;
  double FreeLengthRate(int i) const;

  core::ModuleGeometry<double> geometry_mm_;
  core::ModuleGeometry<double> geometry_m_;  // the same in metres
  PlantParams params_;
  ElasticCable cable_;
  Platform platform_;
  std::vector<Motor> motors_;
  std::vector<TensionSensor> sensors_;
  std::vector<double> home_free_m_;  // free length at motor angle 0
  std::vector<double> command_;
  std::vector<double> applied_;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  std::vector<double> tension_;
  std::vector<float> reading_;
  std::vector<bool> cut_;
  Eigen::Vector3d external_ = Eigen::Vector3d::Zero();
  std::mt19937 rng_;
  uint64_t time_us_ = 0;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_MODULE_PLANT_H_
