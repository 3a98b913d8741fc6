#include "cdra/app/cable_units.h"

#include <cmath>

#include "cdra/core/scalar.h"

namespace cdra::app {

CableUnits::CableUnits(const Parameters& p)
    : mm_per_count_(2.0f * core::Pi<float>() * p.actuation.drum_radius_mm /
                    (static_cast<float>(p.actuation.counts_per_rev) *
                     p.actuation.belt_ratio)),
      drum_radius_m_(p.actuation.drum_radius_mm * 1e-3f),
      belt_ratio_(p.actuation.belt_ratio) {
  strain_per_n_ = p.actuation.cable_stiffness_n > 0.0f
                      ? 1.0f / p.actuation.cable_stiffness_n
                      : 0.0f;
  for (int i = 0; i < kMaxCables; ++i) {
    gain_[i] = p.sensors.gain_n_per_v[i];
    offset_[i] = p.sensors.offset_v[i];
  }
}

float CableUnits::LengthMm(int32_t counts, int32_t home_counts,
                           float home_mm) const {
  // The difference first, in integers, so that float rounding does not grow
  // with the absolute count.
  const int32_t wound = counts - home_counts;
  return home_mm - static_cast<float>(wound) * mm_per_count_;
}

int32_t CableUnits::Counts(float length_mm, int32_t home_counts,
                           float home_mm) const {
  const float wound = (home_mm - length_mm) / mm_per_count_;
  return home_counts + static_cast<int32_t>(std::lround(wound));
}

float CableUnits::StretchedMm(float free_mm, float tension_n) const {
  return free_mm * (1.0f + strain_per_n_ * std::fmax(tension_n, 0.0f));
}

float CableUnits::FreeMm(float length_mm, float tension_n) const {
  return length_mm / (1.0f + strain_per_n_ * std::fmax(tension_n, 0.0f));
}

float CableUnits::MotorTorque(float tension_n) const {
  return tension_n * drum_radius_m_ / belt_ratio_;
}

float CableUnits::Tension(float motor_torque_nm) const {
  return motor_torque_nm * belt_ratio_ / drum_radius_m_;
}

float CableUnits::SensorTension(int cable, float volts) const {
  return gain_[cable] * (volts - offset_[cable]);
}

}  // namespace cdra::app
