#include "cdra/app/cable_loop.h"

#include "cdra/core/scalar.h"

namespace cdra::app {
namespace {

// The integral keeps growing only where that does not push further into a
// clip (conditional integration).
float Integrate(float integral, float error, float dt, bool clipped_high,
                bool clipped_low) {
  if ((clipped_high && error > 0.0f) || (clipped_low && error < 0.0f)) {
    return integral;
  }
  return integral + error * dt;
}

}  // namespace

CableLoop::CableLoop(const Parameters& p)
    : gains_(p.loop),
      max_speed_(p.actuation.max_speed_mm_s),
      min_tension_(p.limits.min_tension_n),
      max_tension_(p.CommandMaxTension()),
      slew_n_per_s_(p.output.tension_slew_n_per_s),
      drive_mass_kg_(DriveMass(p)) {}

// The drive's inertia J seen at the cable: a winding acceleration a takes
// J (belt / r)^2 a of the motor's force before the cable feels any.
float CableLoop::DriveMass(const Parameters& p) {
  const float r_m = p.actuation.drum_radius_mm * 1e-3f;
  const float k = p.actuation.belt_ratio / r_m;
  return p.feedforward.drive_inertia_kg_m2 * k * k;
}

void CableLoop::set_reference_acceleration(
    const core::CableVector<float>& l_ddot) {
  const int m = static_cast<int>(l_ddot.size());
  for (int i = 0; i < kMaxCables; ++i) {
    // mm/s^2 of length; winding is -l, and kg mm/s^2 is 1e-3 N.
    inertial_[i] = i < m ? -drive_mass_kg_ * l_ddot(i) * 1e-3f : 0.0f;
  }
}

float CableLoop::Slew(int i, float t, float dt) {
  if (slew_primed_ && slew_n_per_s_ > 0.0f) {
    const float step = slew_n_per_s_ * dt;
    t = core::Clamp(t, last_position_[i] - step, last_position_[i] + step);
  }
  last_position_[i] = t;
  return t;
}

void CableLoop::Reset() {
  slew_primed_ = false;
  for (int i = 0; i < kMaxCables; ++i) {
    length_integral_[i] = 0.0f;
    tension_integral_[i] = 0.0f;
    inertial_[i] = 0.0f;
  }
  position_mask_ = 0;
}

float CableLoop::PositionCable(int i, float e, float e_integrated, float wind,
                               float ref_wind, float feedforward,
                               bool integral_in_push, float dt,
                               CableLoopOutput* out) {
  float push = gains_.position_kp * e;
  if (integral_in_push) push += gains_.position_ki * length_integral_[i];
  const bool governed = (wind >= max_speed_ && push > 0.0f) ||
                        (wind <= -max_speed_ && push < 0.0f);
  if (governed) push = 0.0f;
  out->speed_limited = out->speed_limited || governed;
  const float t_ff = core::Clamp(feedforward, min_tension_, max_tension_);
  const float t_wanted =
      t_ff + push + gains_.position_kd * (ref_wind - wind) + inertial_[i];
  const float t_bounded = core::Clamp(t_wanted, min_tension_, max_tension_);
  clipped_[i] = t_wanted - t_bounded;
  const float t = Slew(i, t_bounded, dt);
  out->tension_limited = out->tension_limited || t != t_wanted;
  length_integral_[i] =
      Integrate(length_integral_[i], e_integrated, dt, t < t_wanted || governed,
                t > t_wanted || governed);
  return t;
}

float CableLoop::TensionCable(int i, float sp, float measured, float wind,
                              float base_wind, float inertial, float dt,
                              CableLoopOutput* out) {
  sp = core::Clamp(sp, min_tension_, max_tension_);
  const float err = sp - measured;
  float t_wanted = sp + inertial + gains_.tension_kp * err +
                   gains_.tension_ki * tension_integral_[i] -
                   gains_.position_kd * (wind - base_wind);
  if (wind > max_speed_ || wind < -max_speed_) {
    const float over = wind > 0.0f ? wind - max_speed_ : wind + max_speed_;
    t_wanted -= gains_.position_kd * over;
    out->speed_limited = true;
  }
  const float t = core::Clamp(t_wanted, min_tension_, max_tension_);
  out->tension_limited = out->tension_limited || t != t_wanted;
  tension_integral_[i] =
      Integrate(tension_integral_[i], err, dt, t<t_wanted, t> t_wanted);
  return t;
}

CableLoopOutput CableLoop::Position(const core::CableVector<float>& length,
                                    const core::CableVector<float>& rate,
                                    const core::CableVector<float>& ref_length,
                                    const core::CableVector<float>& ref_rate,
                                    const core::CableVector<float>& feedforward,
                                    const CableProjector& null_projector,
                                    float dt) {
  const int m = static_cast<int>(length.size());
  const core::CableVector<float> error = length - ref_length;
  const core::CableVector<float> motion_error = error - null_projector * error;
  CableLoopOutput out;
  out.tension.resize(m);
  for (int i = 0; i < m; ++i) {
    const float e = taking_up_ ? motion_error(i) : error(i);
    out.tension(i) =
        PositionCable(i, e, motion_error(i), -rate(i), -ref_rate(i),
                      feedforward(i), true, dt, &out);
  }
  position_mask_ = core::AllCables(m);
  slew_primed_ = true;
  return out;
}

CableLoopOutput CableLoop::Tension(const core::CableVector<float>& tension,
                                   const core::CableVector<float>& rate,
                                   const core::CableVector<float>& setpoint,
                                   float dt) {
  const int m = static_cast<int>(tension.size());
  CableLoopOutput out;
  out.tension.resize(m);
  for (int i = 0; i < m; ++i) {
    out.tension(i) = TensionCable(i, setpoint(i), tension(i), -rate(i), 0.0f,
                                  0.0f, dt, &out);
  }
  position_mask_ = 0;
  return out;
}

CableLoopOutput CableLoop::Hybrid(const core::CableVector<float>& length,
                                  const core::CableVector<float>& rate,
                                  const core::CableVector<float>& tension,
                                  const core::CableVector<float>& ref_length,
                                  const core::CableVector<float>& ref_rate,
                                  const core::CableVector<float>& optimum,
                                  const core::CableVector<float>& rigid_rate,
                                  const CableProjector& null_projector,
                                  const core::StructureMatrix<float>& A,
                                  core::CableMask position, bool integrate,
                                  float dt) {
  const int m = static_cast<int>(length.size());
  const core::CableVector<float> error = length - ref_length;
  const core::CableVector<float> motion_error = error - null_projector * error;
  CableLoopOutput out;
  out.tension.resize(m);
  const unsigned changed = static_cast<unsigned>(position ^ position_mask_);
  core::JointVector<float> unexerted = core::JointVector<float>::Zero(A.rows());
  for (int i = 0; i < m; ++i) {
    if (changed & (1u << i)) {
      length_integral_[i] = 0.0f;
      tension_integral_[i] = 0.0f;
    }
    if (!(position & (1u << i))) continue;
    const float e = motion_error(i);
    const float integral = length_integral_[i];
    out.tension(i) = PositionCable(i, e, e, -rate(i), -ref_rate(i), optimum(i),
                                   false, dt, &out);
    if (!integrate) length_integral_[i] = integral;
    unexerted += A.col(i) * clipped_[i];
  }
  // What the position cables' PID asked for beyond their bounds, the force
  // cables exert: a position cable can only pay out down to T_min, and on a
  // fast move the platform would run on under the force cables' tensions.
  // Nothing clipped (the usual step): no share, and no decomposition of
  // A_force on the 1 kHz path.
  const core::CableVector<float> share =
      unexerted.isZero(0.0f) ? core::CableVector<float>::Zero(m)
                             : core::ForceCableShares(A, position, unexerted);
  for (int i = 0; i < m; ++i) {
    if (position & (1u << i)) continue;
    out.tension(i) =
        TensionCable(i, optimum(i) + share(i), tension(i), -rate(i),
                     -rigid_rate(i), inertial_[i], dt, &out);
    // A force cable that becomes a position cable slews from here.
    last_position_[i] = out.tension(i);
  }
  position_mask_ = position;
  slew_primed_ = true;
  return out;
}

core::CableVector<float> CableLoop::IntegralTensions(int m) const {
  core::CableVector<float> t = core::CableVector<float>::Zero(m);
  for (int i = 0; i < m; ++i) {
    if ((position_mask_ >> i) & 1u) {
      t(i) = gains_.position_ki * length_integral_[i];
    }
  }
  return t;
}

}  // namespace cdra::app
