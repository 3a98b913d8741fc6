#include "cdra/app/od_binding.h"

#include <cmath>

namespace cdra::app {

bool IsConfigurationIndex(uint16_t index) {
  return (index >= od::kModuleIndex && index <= od::kFeedForwardIndex) ||
         (index >= od::kLostCableIndex && index <= od::kCollisionIndex) ||
         (index >= od::kHomeEncoderCountsIndex &&
          index <= od::kHomingTensionGainIndex &&
          index != od::kHomingResultIndex);
}

int16_t ToInt16(float value, float unit) {
  const float x = value / unit;
  if (!(x == x)) return 0;
  if (x >= 32767.0f) return 32767;
  if (x <= -32768.0f) return -32768;
  return static_cast<int16_t>(std::lround(x));
}

uint16_t ToUint16(float value, float unit) {
  const float x = value / unit;
  if (!(x == x) || x >= 65535.0f) return 65535;
  if (x <= 0.0f) return 0;
  return static_cast<uint16_t>(std::lround(x));
}

Parameters ReadParameters(const od::Storage& v) {
  Parameters p{};
  p.module.joint = static_cast<JointType>(v.module.joint_type);
  p.module.cables = v.module.number_of_cables;
  p.module.role = static_cast<Role>(v.module.role);
  for (int i = 0; i < kMaxCables; ++i) {
    p.geometry.base_mm[i][0] = v.cable_base_point_x[i];
    p.geometry.base_mm[i][1] = v.cable_base_point_y[i];
    p.geometry.base_mm[i][2] = v.cable_base_point_z[i];
    p.geometry.platform_mm[i][0] = v.cable_platform_point_x[i];
    p.geometry.platform_mm[i][1] = v.cable_platform_point_y[i];
    p.geometry.platform_mm[i][2] = v.cable_platform_point_z[i];
    p.geometry.home_length_mm[i] = v.home_cable_length[i];
    p.sensors.gain_n_per_v[i] = v.tension_sensor_gain[i];
    p.sensors.offset_v[i] = v.tension_sensor_offset[i];
  }
  for (int k = 0; k < 3; ++k) {
    p.geometry.lower_rad[k] = v.joint_lower_limit[k];
    p.geometry.upper_rad[k] = v.joint_upper_limit[k];
  }
  const od::CableActuationUnit& a = v.cable_actuation_unit;
  p.actuation = {a.encoder_counts_per_motor_revolution,
                 a.belt_ratio,
                 a.drum_radius,
                 a.maximum_spooling_speed,
                 a.maximum_tension,
                 a.cable_stiffness};
  const od::LoopGains& g = v.loop_gains;
  p.loop = {g.position_kp, g.position_ki, g.position_kd, g.tension_kp,
            g.tension_ki};
  const od::Limits& l = v.limits;
  p.limits = {l.minimum_tension, l.maximum_tension, l.following_error_window,
              l.fk_residual_limit};
  const od::TensionDistribution& d = v.tension_distribution;
  p.distribution = {d.lower_tension_level,
                    static_cast<ControlLaw>(d.control_law), d.stiffness_target};
  const od::ControlTiming& t = v.control_timing;
  p.timing = {t.overrun_limit, t.overrun_drain_interval};
  const od::SignalFilters& f = v.signal_filters;
  p.filters = {f.tension_filter_cut_off, f.cable_rate_filter_cut_off};
  const od::FaultThresholds& ft = v.fault_thresholds;
  p.faults = {ft.low_tension_fraction, ft.high_tension_margin,
              ft.tension_fault_persistence, ft.joint_limit_margin,
              ft.fk_residual_settle_time};
  const od::TakeUp& tu = v.take_up;
  p.take_up = {tu.taut_tension_fraction, tu.rest_speed, tu.hold_time,
               tu.timeout};
  p.output = {v.position_loop_output.tension_slew_limit};
  p.feedforward = {v.feed_forward.drive_inertia};
  p.safety = {v.lost_cable.wind_in_travel, v.lost_cable.persistence,
              v.collision.threshold,
              static_cast<CollisionReaction>(v.collision.reaction),
              v.collision.persistence};
  return p;
}

void WriteModule(const ModuleParams& module, const GeometryParams& geometry,
                 od::Storage* v) {
  v->module.joint_type = static_cast<uint8_t>(module.joint);
  v->module.number_of_cables = module.cables;
  v->module.role = static_cast<uint8_t>(module.role);
  for (int i = 0; i < kMaxCables; ++i) {
    v->cable_base_point_x[i] = geometry.base_mm[i][0];
    v->cable_base_point_y[i] = geometry.base_mm[i][1];
    v->cable_base_point_z[i] = geometry.base_mm[i][2];
    v->cable_platform_point_x[i] = geometry.platform_mm[i][0];
    v->cable_platform_point_y[i] = geometry.platform_mm[i][1];
    v->cable_platform_point_z[i] = geometry.platform_mm[i][2];
    v->home_cable_length[i] = geometry.home_length_mm[i];
  }
  for (int k = 0; k < 3; ++k) {
    v->joint_lower_limit[k] = geometry.lower_rad[k];
    v->joint_upper_limit[k] = geometry.upper_rad[k];
  }
}

core::JointVector<float> JointSetpoint(const od::Storage& v, int dof) {
  core::JointVector<float> q(dof);
  for (int k = 0; k < dof; ++k) {
    q(k) = static_cast<float>(v.joint_angle_setpoint[k]) * kAngleUnitRad;
  }
  return q;
}

core::JointVector<float> JointRateSetpoint(const od::Storage& v, int dof) {
  core::JointVector<float> q_dot(dof);
  for (int k = 0; k < dof; ++k) {
    q_dot(k) =
        static_cast<float>(v.joint_velocity_setpoint[k]) * kAngleRateUnitRadS;
  }
  return q_dot;
}

core::CableVector<float> LengthSetpoint(const od::Storage& v, int cables) {
  core::CableVector<float> l(cables);
  for (int i = 0; i < cables; ++i) {
    l(i) = static_cast<float>(v.cable_length_setpoint[i]) * kLengthUnitMm;
  }
  return l;
}

core::CableVector<float> TensionSetpoint(const od::Storage& v, int cables) {
  core::CableVector<float> t(cables);
  for (int i = 0; i < cables; ++i) {
    t(i) = static_cast<float>(v.cable_tension_setpoint[i]) * kTensionUnitN;
  }
  return t;
}

void WriteCableTelemetry(const ModuleMeasurement& m, od::Storage* v) {
  for (int i = 0; i < kMaxCables; ++i) {
    const bool used = i < m.length.size();
    v->cable_length[i] = used ? ToUint16(m.length(i), kLengthUnitMm) : 0;
    v->cable_tension[i] = used ? ToInt16(m.tension(i), kTensionUnitN) : 0;
  }
}

void WritePoseTelemetry(const ModuleMeasurement& m, od::Storage* v) {
  for (int k = 0; k < 3; ++k) {
    const bool used = m.pose_known && k < m.joints.size();
    v->joint_angle[k] = used ? ToInt16(m.joints(k), kAngleUnitRad) : 0;
  }
  v->fk_residual = m.fk_ran ? ToUint16(m.fk_residual, kLengthUnitMm) : 0;
}

void WriteDistributionTelemetry(const ModuleController& c, od::Storage* v) {
  v->position_cables = c.position_cables();
  v->position_conditioning = c.conditioning();
  v->module_stiffness = c.stiffness();
  v->stiffness_tension_level = c.stiffness_level();
}

void WriteSafetyTelemetry(core::CableMask lost,
                          const core::WrenchVector<float>& moment,
                          od::Storage* v) {
  v->lost_cables = lost;
  for (int k = 0; k < 3; ++k) {
    v->estimated_external_moment[k] = k < moment.size() ? moment(k) : 0.0f;
  }
}

}  // namespace cdra::app
