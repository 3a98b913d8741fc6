// The cable loops: per cable, the tension its motor must hold, from either
// a position PID on the cable's length or a PI on its measured tension
// (0x2050). Both respect the limits every command shares: the tension stays
// within [T_min, T_max] (0x2060 sub 1, the lower of 0x2060 sub 2 and the
// unit's 250 N), so every cable stays taut and none is overloaded, and the
// spooling speed the loop asks for stays within the unit's 0.3 m/s
// (§5.2.1).
//
// Position (cables only pull, §5.3, so the loop works on tension): with
// e = l - l_ref (positive: too long, wind in), I its integral, and winding
// rates w = -l_dot, w_ref = -l_ref_dot,
//   push = kp e + ki I
//   T    = clamp(T_ff + push + kd (w_ref - w), T_min, T_max)
// a PID on length with the reference rate fed forward; T_ff is the
// optimal tension (module_controller.h). The spooling speed limit is a
// governor: at |w| >= v_max the push may not drive the drum further in that
// direction (it is dropped), so the damping term alone brakes it back. (The
// reference itself never asks for more than v_max: setpoint.h.) I
// integrates only the part of e a pose change can remove, (I - N) e with N
// the null projector of null_projector.h: the rest is cable stretch under the
// internal tension, which the feed-forward, not the positions, decides
// (integrating it would wind every cable down to T_min). I also stops
// where a clip would be pushed further (anti-windup).
//
// While the module takes up its slack (take_up.h), e in push is (I - N) e
// too: the null-space part of e is then slack, cable paid out that no pose
// explains, and the P term would read it as a huge error; left to the
// feed-forward, it is wound in at the pace the damping sets (w = T_ff / kd,
// about 0.25 m/s with the defaults), while the pose is held.
//
// Tension: with T_sp clipped to [T_min, T_max] and err = T_sp - T_meas,
//   T = clamp(T_sp + kp_t err + ki_t J - kd w - kd overspeed, T_min, T_max)
// where J integrates err (anti-windup as above). The drum and its cable are
// a stiff, nearly undamped spring-mass, so the loop damps the drum's own
// motion (-kd w, the position loop's kd); overspeed = w - v_max (or
// w + v_max) when |w| > v_max brakes a cable that runs away on top.
//
// Slew limit (0x2084, 0 none): a position cable's output tension changes by
// at most slew * dt per step, from the previous step's output (none before
// the first step after a Reset), so a setpoint step or a sensor glitch does
// not jerk the cables; a slewed output counts as a clip for the anti-windup
// and for tension_limited.
//
// Acceleration feed-forward (0x2086): the motor's force is the cable's
// tension plus the drive's inertia J (rotor, drum, pulleys at the motor
// shaft) times its angular acceleration, so a reference that accelerates
// the winding at w_ref_dot = -l_ref_ddot (from the module's acceleration map,
// setpoint.h) needs M w_ref_dot more force, M = J (belt / r)^2 the drive's
// mass seen at the cable (1.6 kg for the defaults), or the tension sags
// (or peaks) by as much while the platform accelerates, and the position
// loop's error pays for it. Every position cable and, under the hybrid law,
// every force cable (its drum accelerates the same) gets M w_ref_dot on
// top of its command; none in the pure tension mode (no reference).
//
// Hybrid (§5.3.1, eqs 5.1-5.2): the n position cables run the position PID
// above with their optimal tensions fed forward, on the motion part of
// their length error, (I - N) e, so that the stretch under the tensions is
// not read as a pose error; their integral action is not in their commands
// but the wrench estimate of IntegralTensions. The m - n force cables run the
// tension PI on their optimal tensions, damped not against their drum's own
// motion (-kd w, which would drag on every move of the platform, and the
// position cables, only able to lower their tensions to T_min, could not
// overcome it on a fast one) but against its motion relative to the platform's:
// -kd (w - w_rigid), w_rigid the winding rate the platform's motion gives the
// cable, from the position cables' measured rates (position_cables.h,
// ImpliedCableRates). That is the stretch rate of the cable, the drum-cable
// mode the damping is for. A cable that changes kind (also from or to the
// all-position law) starts with its integrators cleared.
#ifndef CDRA_APP_CABLE_LOOP_H_
#define CDRA_APP_CABLE_LOOP_H_

#include "cdra/app/null_projector.h"
#include "cdra/app/parameters.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/types.h"

namespace cdra::app {

struct CableLoopOutput {
  core::CableVector<float> tension;  // N, within [T_min, T_max]
  bool speed_limited = false;        // the speed governor acted
  bool tension_limited = false;      // some T was clipped
};

class CableLoop {
 public:
  CableLoop() = default;
  explicit CableLoop(const Parameters& p);

  // Clears the integrators (on enable, and on a change of mode), and the
  // acceleration feed-forward.
  void Reset();
  // The reference's cable accelerations (mm/s^2) for the next step's
  // inertial feed-forward.
  void set_reference_acceleration(const core::CableVector<float>& l_ddot);
  // Whether the module is taking up slack (only the motion part of the
  // length error pushes).
  void set_taking_up(bool taking_up) { taking_up_ = taking_up; }

  // Position control of every cable. Vectors have the module's m entries:
  // measured lengths (mm) and rates (mm/s), references, and the
  // feed-forward tensions (N); `null_projector` is N at the pose.
  CableLoopOutput Position(const core::CableVector<float>& length,
                           const core::CableVector<float>& rate,
                           const core::CableVector<float>& ref_length,
                           const core::CableVector<float>& ref_rate,
                           const core::CableVector<float>& feedforward,
                           const CableProjector& null_projector, float dt);

  // Tension control of every cable: measured tensions (N) and rates
  // (mm/s), tension setpoints (N).
  CableLoopOutput Tension(const core::CableVector<float>& tension,
                          const core::CableVector<float>& rate,
                          const core::CableVector<float>& setpoint, float dt);

  // The hybrid law: the cables of `position` on position, the others on
  // tension. `optimum` (N) is the position cables' feed-forward and the
  // force cables' setpoint; `rigid_rate` (mm/s) the rates the platform's
  // motion gives every cable; `null_projector` N at the reference pose. The
  // position cables' integral action is not in their commands but in
  // IntegralTensions, for the optimum; `integrate` false freezes it (the
  // optimum could not carry more).
  CableLoopOutput Hybrid(const core::CableVector<float>& length,
                         const core::CableVector<float>& rate,
                         const core::CableVector<float>& tension,
                         const core::CableVector<float>& ref_length,
                         const core::CableVector<float>& ref_rate,
                         const core::CableVector<float>& optimum,
                         const core::CableVector<float>& rigid_rate,
                         const CableProjector& null_projector,
                         const core::StructureMatrix<float>& A,
                         core::CableMask position, bool integrate, float dt);
  // The tensions (N) of the hybrid position cables' integral action, ki I,
  // zero on the other cables: A times this is the moment they ask for, the
  // estimate of the wrench the cables must carry that no model gives.
  core::CableVector<float> IntegralTensions(int m) const;

  float min_tension() const { return min_tension_; }
  float max_tension() const { return max_tension_; }

 private:
  // One cable's position PID: e pushes, e_integrated is integrated; wind
  // and ref_wind are the measured and reference winding rates (mm/s).
  float PositionCable(int i, float e, float e_integrated, float wind,
                      float ref_wind, float feedforward, bool integral_in_push,
                      float dt, CableLoopOutput* out);
  // One cable's tension PI on setpoint sp (N), damping the winding rate
  // wind - base_wind (mm/s); inertial (N) the acceleration feed-forward.
  float TensionCable(int i, float sp, float measured, float wind,
                     float base_wind, float inertial, float dt,
                     CableLoopOutput* out);
  static float DriveMass(const Parameters& p);

  LoopParams gains_{};
  float max_speed_ = 0.0f;
  float min_tension_ = 0.0f;
  float max_tension_ = 0.0f;
  float slew_n_per_s_ = 0.0f;
  float drive_mass_kg_ = 0.0f;       // M = J (belt / r)^2
  float inertial_[kMaxCables] = {};  // N, M w_ref_dot per cable
  bool taking_up_ = false;
  core::CableMask position_mask_ = 0;     // the last step's position cables
  bool slew_primed_ = false;              // last_position_ holds outputs
  float last_position_[kMaxCables] = {};  // N, the previous step's outputs
  // N, how far the last PositionCable of each cable was clipped at a
  // tension bound (wanted minus bounded; 0 within the bounds).
  float clipped_[kMaxCables] = {};
  // The output toward `t` within the slew limit of cable i's last one.
  float Slew(int i, float t, float dt);
  float length_integral_[kMaxCables] = {};   // mm s
  float tension_integral_[kMaxCables] = {};  // N s
};

}  // namespace cdra::app

#endif  // CDRA_APP_CABLE_LOOP_H_
