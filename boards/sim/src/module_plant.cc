#include "module_plant.h"

#include <cmath>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module_joints.h"

namespace cdra::sim {
namespace {

constexpr double kMetresPerMm = 1e-3;

// The joint rates as the core's n-vectors: omega_y, or omega.
core::JointVector<double> DofRates(core::JointType type,
                                   const Eigen::Vector3d& omega) {
  core::JointVector<double> w(type == core::JointType::kRevolute ? 1 : 3);
  if (type == core::JointType::kRevolute) {
    w(0) = omega.y();
  } else {
    w << omega.x(), omega.y(), omega.z();
  }
  return w;
}

}  // namespace

PlatformParams DefaultPlatform(int module_index) {
  PlatformParams p;
  p.damping_nm_s = 0.01;
  switch (module_index) {
    case core::kShoulder:
      p.inertia_kg_m2 = Eigen::Vector3d(0.02, 0.02, 0.005);
      break;
    case core::kElbow:
      p.inertia_kg_m2 = Eigen::Vector3d(0.01, 0.01, 0.002);
      break;
    default:
      p.inertia_kg_m2 = Eigen::Vector3d(0.002, 0.002, 0.001);
      break;
  }
  return p;
}

ModulePlant::ModulePlant(const core::ModuleGeometry<double>& geometry_mm,
                         const PlantParams& params)
    : geometry_mm_(geometry_mm),
      geometry_m_(geometry_mm),
      params_(params),
      cable_(params.cable),
      platform_(geometry_mm.type, params.platform),
      rng_(params.seed) {
  geometry_m_.base *= kMetresPerMm;
  geometry_m_.platform *= kMetresPerMm;
  const int m = geometry_mm.cables();
  const core::CableVector<double> home =
      core::CableLengths(geometry_m_, Eigen::Matrix3d::Identity().eval());
  for (int i = 0; i < m; ++i) {
    motors_.emplace_back(params.motor);
    sensors_.emplace_back(i < static_cast<int>(params.sensors.size())
                              ? params.sensors[i]
                              : TensionSensorParams{});
    home_free_m_.push_back(home(i));
  }
  command_.assign(m, 0.0);
  applied_.assign(m, 0.0);
  tension_.assign(m, 0.0);
  reading_.assign(m, 0.0f);
  cut_.assign(m, false);
  for (int i = 0; i < m; ++i) reading_[i] = sensors_[i].Read(0.0, rng_);
  if (!params.start_joints.empty()) {
    core::JointVector<double> q(static_cast<int>(params.start_joints.size()));
    for (int k = 0; k < q.size(); ++k) q(k) = params.start_joints[k];
    const Eigen::Matrix3d r = core::ModuleRotation(geometry_m_, q);
    platform_.set_state(r, Eigen::Vector3d::Zero());
    // Each drum where its cable is just taut at that pose.
    const core::CableVector<double> l = core::CableLengths(geometry_m_, r);
    for (int i = 0; i < m; ++i) {
      const double wound = home_free_m_[i] - l(i);
      motors_[i].set_state(wound / params.transmission.Wound(1.0), 0.0);
    }
  }
}

Eigen::Vector3d ModulePlant::ClampMoment() const {
  if (!params_.homing_clamps) return Eigen::Vector3d::Zero();
  // Stiff against the platform's inertia (150 rad/s), critically damped.
  constexpr double kOmega = 150.0;
  const Eigen::Matrix3d r = platform_.rotation();
  const Eigen::Vector3d w = platform_.angular_velocity();
  const Eigen::Vector3d& inertia = params_.platform.inertia_kg_m2;
  if (geometry_m_.type == core::JointType::kRevolute) {
    const double alpha = std::atan2(r(0, 2), r(2, 2));
    if (alpha >= 0.0) return Eigen::Vector3d::Zero();
    const double i = inertia.y();
    return Eigen::Vector3d(0.0, -i * kOmega * (kOmega * alpha + 2.0 * w.y()),
                           0.0);
  }
  // The tilt: the rotation taking the platform's z axis back to the base's,
  // and the angular velocity across the platform's z axis; the twist about
  // it is free.
  const Eigen::Vector3d z = r.col(2);
  const Eigen::Vector3d axis = z.cross(Eigen::Vector3d::UnitZ());
  const double s = axis.norm();
  const double theta = std::atan2(s, z.z());
  const Eigen::Vector3d back =
      s > 1e-12 ? Eigen::Vector3d(axis * (theta / s)) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d tilt_rate = w - w.dot(z) * z;
  const double i = inertia.x();
  return i * kOmega * (kOmega * back - 2.0 * tilt_rate);
}

Eigen::Vector3d ModulePlant::StopMoment() const {
  return JointStopMoment(geometry_m_, params_.joint_stops,
                         params_.platform.inertia_kg_m2, platform_.rotation(),
                         platform_.angular_velocity());
}

double ModulePlant::FreeLength(int i) const {
  return home_free_m_[i] - params_.transmission.Wound(motors_[i].angle());
}

double ModulePlant::FreeLengthRate(int i) const {
  return -params_.transmission.Wound(motors_[i].velocity());
}

void ModulePlant::Step() {
  const double dt = params_.step_us * 1e-6;
  const core::CableState<double> s =
      core::ComputeCables(geometry_m_, platform_.rotation());
  const core::StructureMatrix<double> a = core::Structure(geometry_m_, s);
  // Cable rates L_dot = J omega = -A^T omega (3.20, 4.2).
  const core::JointVector<double> w =
      DofRates(geometry_m_.type, platform_.angular_velocity());
  const core::CableVector<double> l_dot = -(a.transpose() * w);
  const int m = cables();
  core::CableVector<double> t(m);
  for (int i = 0; i < m; ++i) {
    t(i) = cut_[i] ? 0.0
                   : cable_.Tension(s.length(i), l_dot(i), FreeLength(i),
                                    FreeLengthRate(i));
    tension_[i] = t(i);
    reading_[i] = sensors_[i].Read(t(i), rng_);
  }
  // The cables' moment about the joint, M = A t (4.1).
  const core::JointVector<double> moment_dof = a * t;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  if (geometry_m_.type == core::JointType::kRevolute) {
    moment.y() = moment_dof(0) + external_.y();
  } else {
    moment = moment_dof + external_;
  }
  for (int i = 0; i < m; ++i) {
    motors_[i].Step(applied_[i], params_.transmission.MotorLoad(t(i)), dt);
  }
  platform_.Step(moment + ClampMoment() + StopMoment() + gravity_, dt);
  time_us_ += params_.step_us;
}

int32_t ModulePlant::EncoderCounts(int cable) const {
  return params_.encoder.Counts(motors_[cable].angle());
}

double ModulePlant::length_mm(int cable) const {
  return core::CableLengths(geometry_mm_, platform_.rotation())(cable);
}

double ModulePlant::free_length_mm(int cable) const {
  return FreeLength(cable) / kMetresPerMm;
}

core::JointVector<double> ModulePlant::joints() const {
  return core::ModuleJoints(geometry_mm_, platform_.rotation());
}

double ModulePlant::Energy() const {
  double e = platform_.KineticEnergy();
  const core::CableVector<double> l =
      core::CableLengths(geometry_m_, platform_.rotation());
  for (int i = 0; i < cables(); ++i) {
    const double v = motors_[i].velocity();
    e += 0.5 * params_.motor.rotor_inertia_kg_m2 * v * v;
    const double l0 = FreeLength(i);
    const double stretch = l(i) - l0;
    if (stretch > 0.0)
      e += 0.5 * params_.cable.k_prime_n / l0 * stretch * stretch;
  }
  return e;
}

}  // namespace cdra::sim
