// Conversions between the actuation unit's raw quantities and cable terms
// (§5.2.1): encoder counts <-> cable length, cable tension <-> motor torque,
// tension-sensor readings -> tension, free cable length <-> stretched length.
//
// The encoder counts measure the free (unstretched) cable paid out by the
// drum. Under tension T a cable of free length l0 is l0 (1 + T/k') long:
// the linear spring of stiffness k_i = k'/l_i of thesis (4.11), where the
// T/k' term the thesis neglects in the stiffness is the stretch itself. At
// the 250 N rating and the default k' = 5e4 N that is 0.5 % of the length
// (0.75 mm of a 150 mm cable), which the tool tip, some 900 mm out, turns
// into millimetres; so the controller's cable lengths (the position loop's
// measurement, the forward kinematics) are the stretched ones.
//
// One encoder count is 2 pi r / (counts_per_rev * belt_ratio) of cable: the
// encoder sits on the motor, which turns belt_ratio times per drum turn.
// A drum of radius r holding tension T needs T r at the drum, so T r /
// belt_ratio at the motor (the belt's losses are left to the loops). Signs
// as in parameters.h: counts and positive torque both wind cable in.
#ifndef CDRA_APP_CABLE_UNITS_H_
#define CDRA_APP_CABLE_UNITS_H_

#include <cstdint>

#include "cdra/app/parameters.h"

namespace cdra::app {

class CableUnits {
 public:
  CableUnits() = default;
  explicit CableUnits(const Parameters& p);

  // Cable per encoder count, mm.
  float mm_per_count() const { return mm_per_count_; }

  // Free cable length from the counts, given the counts and free length at
  // the zero (home_counts).
  float LengthMm(int32_t counts, int32_t home_counts, float home_mm) const;

  // The length (mm) under tension T (N) of a cable of free length free_mm,
  // and back; k' = 0 (0x2030 sub 6) takes the cables as rigid. A negative
  // reading (noise on a slack cable) stretches nothing: cables never push.
  float StretchedMm(float free_mm, float tension_n) const;
  float FreeMm(float length_mm, float tension_n) const;

  // The counts at which the cable has `length_mm` (nearest count): the
  // inverse of LengthMm, for plant models (boards/sim) and tests.
  int32_t Counts(float length_mm, int32_t home_counts, float home_mm) const;

  // Motor torque (N m) holding cable tension T (N), and back.
  float MotorTorque(float tension_n) const;
  float Tension(float motor_torque_nm) const;

  // Calibrated tension (N) of cable i from its sensor's reading (V).
  float SensorTension(int cable, float volts) const;

 private:
  // The strain per newton, 1/k' (0 for rigid cables).
  float strain_per_n_ = 0.0f;
  float mm_per_count_ = 0.0f;
  float drum_radius_m_ = 0.0f;
  float belt_ratio_ = 1.0f;
  float gain_[kMaxCables] = {};
  float offset_[kMaxCables] = {};
};

}  // namespace cdra::app

#endif  // CDRA_APP_CABLE_UNITS_H_
