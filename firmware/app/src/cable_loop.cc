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
      slew_n_per_s_(p.output.tension_slew_n_per_s) {}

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
  }
}

CableLoopOutput CableLoop::Position(const core::CableVector<float>& length,
                                    const core::CableVector<float>& rate,
                                    const core::CableVector<float>& ref_length,
                                    const core::CableVector<float>& ref_rate,
                                    const core::CableVector<float>& feedforward,
                                    const CableProjector& null_projector,
                                    float dt) {
  const int m = static_cast<int>(length.size());
  const float kd = gains_.position_kd;
  const core::CableVector<float> error = length - ref_length;
  const core::CableVector<float> motion_error = error - null_projector * error;
  CableLoopOutput out;
  out.tension.resize(m);
  for (int i = 0; i < m; ++i) {
    const float e = taking_up_ ? motion_error(i) : error(i);
    const float wind = -rate(i);
    float push =
        gains_.position_kp * e + gains_.position_ki * length_integral_[i];
    const bool governed = (wind >= max_speed_ && push > 0.0f) ||
                          (wind <= -max_speed_ && push < 0.0f);
    if (governed) push = 0.0f;
    out.speed_limited = out.speed_limited || governed;
    const float t_ff = core::Clamp(feedforward(i), min_tension_, max_tension_);
    const float t_wanted = t_ff + push + kd * (-ref_rate(i) - wind);
    const float t =
        Slew(i, core::Clamp(t_wanted, min_tension_, max_tension_), dt);
    out.tension_limited = out.tension_limited || t != t_wanted;
    length_integral_[i] =
        Integrate(length_integral_[i], motion_error(i), dt,
                  t < t_wanted || governed, t > t_wanted || governed);
    out.tension(i) = t;
  }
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
    const float sp = core::Clamp(setpoint(i), min_tension_, max_tension_);
    const float err = sp - tension(i);
    const float wind = -rate(i);
    float t_wanted = sp + gains_.tension_kp * err +
                     gains_.tension_ki * tension_integral_[i] -
                     gains_.position_kd * wind;
    if (wind > max_speed_ || wind < -max_speed_) {
      const float over = wind > 0.0f ? wind - max_speed_ : wind + max_speed_;
      t_wanted -= gains_.position_kd * over;
      out.speed_limited = true;
    }
    const float t = core::Clamp(t_wanted, min_tension_, max_tension_);
    out.tension_limited = out.tension_limited || t != t_wanted;
    tension_integral_[i] =
        Integrate(tension_integral_[i], err, dt, t<t_wanted, t> t_wanted);
    out.tension(i) = t;
  }
  return out;
}

}  // namespace cdra::app
