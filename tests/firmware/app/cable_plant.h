// A minimal plant for the loop tests, in double and SI units inside: per
// cable a motor and drum, reflected to the cable as a mass with viscous
// friction, pulled by the motor torque (F = tau * belt / r) and by the
// cable; an elastic cable that only pulls, T = k max(0, L(R) - s) with s
// the cable paid out (unstretched) and L(R) the geometric length (3.13);
// and the platform turning about its joint (inertia, damping) under the
// cable torques A T (4.1). No gravity. The real plant model of boards/sim
// is a separate piece; this one only has to be physical enough that a loop
// that does not work cannot pass.
#ifndef CDRA_TESTS_FIRMWARE_APP_CABLE_PLANT_H_
#define CDRA_TESTS_FIRMWARE_APP_CABLE_PLANT_H_

#include <Eigen/Geometry>
#include <cmath>

#include "cdra/app/cable_units.h"
#include "cdra/app/parameters.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "fake_hal.h"

namespace cdra::testing {

class CablePlant {
 public:
  struct Config {
    double drum_mass_kg = 1.6;  // 1e-5 kg m^2 rotor through 4:1, 10 mm
    double drum_damping = 5.0;  // N s/m
    // The thesis chose cables that stretch under 0.5 % at the maximum
    // tension (§5.2.1a): EA >= 250 N / 0.005 = 50 kN, here over 0.5 m of
    // cable from drum to platform. The drums measure the unstretched
    // length, so uneven tensions show in the FK residual: stiffness is what
    // keeps it under its 2 mm limit (0x2060 sub 4).
    double cable_stiffness = 100000.0;  // N/m
    double inertia = 0.005;             // kg m^2
    double platform_damping = 0.05;     // N m s/rad
    double substep_s = 1e-4;
    bool locked_platform = false;  // held fixed, as in a homing clamp
    core::Vec3<double> load_nm = core::Vec3<double>::Zero();  // on the platform
  };

  CablePlant(const app::Parameters& p, const Config& c)
      : c_(c),
        units_(p),
        home_mm_(app::HomeLengths(p).cast<double>()),
        g_mm_(app::ModuleGeometryOf(p).Cast<double>()),
        m_(p.cables()),
        radius_m_(p.actuation.drum_radius_mm * 1e-3),
        belt_(p.actuation.belt_ratio) {
    g_m_ = g_mm_;
    g_m_.base *= 1e-3;
    g_m_.platform *= 1e-3;
    R_.setIdentity();
    omega_.setZero();
    const core::CableVector<double> l = core::CableLengths(g_m_, R_);
    s_ = l;  // taut, unloaded
    s_dot_ = core::CableVector<double>::Zero(m_);
    for (int i = 0; i < m_; ++i) {
      gain_[i] = p.sensors.gain_n_per_v[i];
      offset_[i] = p.sensors.offset_v[i];
    }
  }

  // Advances dt seconds with the motors' torques held.
  void Step(double dt, const FakeMotors& motors) {
    const int n = static_cast<int>(std::ceil(dt / c_.substep_s - 1e-9));
    const double h = dt / n;
    for (int k = 0; k < n; ++k) Substep(h, motors);
  }

  // Encoder counts (home at count 0) and sensor volts of the state.
  void Write(FakeEncoders* enc, FakeTensionSensors* sensors) const {
    const core::CableVector<double> t = Tensions();
    for (int i = 0; i < m_; ++i) {
      enc->counts[i] = units_.Counts(static_cast<float>(s_(i) * 1e3), 0,
                                     static_cast<float>(home_mm_(i)));
      sensors->volts[i] = static_cast<float>(t(i) / gain_[i] + offset_[i]);
    }
  }

  core::CableVector<double> Tensions() const {
    const core::CableVector<double> l = core::CableLengths(g_m_, R_);
    core::CableVector<double> t(m_);
    for (int i = 0; i < m_; ++i) {
      t(i) = c_.cable_stiffness * std::fmax(0.0, l(i) - s_(i));
    }
    return t;
  }
  // Pays `mm` more of cable out of drum i, as a drum turning free while
  // unpowered does: slack.
  void PayOut(int i, double mm) { s_(i) += mm * 1e-3; }
  // Cable paid out per drum, mm, and its rate, mm/s.
  core::CableVector<double> PaidOutMm() const { return s_ * 1e3; }
  core::CableVector<double> PayoutRateMmS() const { return s_dot_ * 1e3; }
  const core::Mat3<double>& rotation() const { return R_; }
  core::Vec3<double> omega() const { return omega_; }

 private:
  void Substep(double h, const FakeMotors& motors) {
    const core::CableState<double> cs = core::ComputeCables(g_m_, R_);
    core::CableVector<double> t(m_);
    core::Vec3<double> torque = core::Vec3<double>::Zero();
    for (int i = 0; i < m_; ++i) {
      t(i) = c_.cable_stiffness * std::fmax(0.0, cs.length(i) - s_(i));
      // (4.1): the cable pulls P_i towards B_i; a_i = l_i x p_i.
      torque += t(i) * cs.unit.col(i).cross(cs.p.col(i));
    }
    for (int i = 0; i < m_; ++i) {
      const double pull =
          motors.enabled ? double{motors.torque[i]} * belt_ / radius_m_ : 0.0;
      const double acc =
          (t(i) - pull - c_.drum_damping * s_dot_(i)) / c_.drum_mass_kg;
      s_dot_(i) += acc * h;
      s_(i) += s_dot_(i) * h;
    }
    if (c_.locked_platform) return;
    torque += c_.load_nm;
    if (g_m_.type == core::JointType::kRevolute)
      torque = {0.0, torque.y(), 0.0};
    omega_ += (torque - c_.platform_damping * omega_) / c_.inertia * h;
    const double w = omega_.norm();
    if (w > 0.0) {
      R_ = Eigen::AngleAxisd(w * h, omega_ / w).toRotationMatrix() * R_;
    }
  }

  Config c_;
  app::CableUnits units_;
  core::CableVector<double> home_mm_;
  core::ModuleGeometry<double> g_mm_;
  core::ModuleGeometry<double> g_m_;
  int m_;
  double radius_m_;
  double belt_;
  double gain_[8] = {};
  double offset_[8] = {};
  core::Mat3<double> R_;
  core::Vec3<double> omega_;
  core::CableVector<double> s_;
  core::CableVector<double> s_dot_;
};

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_APP_CABLE_PLANT_H_
