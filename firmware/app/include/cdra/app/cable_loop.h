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
// Slew limit (0x2084, 0 none): the position loop's output tension changes by
// at most slew * dt per step and cable, from the previous step's output
// (none before the first step after a Reset), so a setpoint step or a
// sensor glitch does not jerk the cables; a slewed output counts as a clip
// for the anti-windup and for tension_limited.
//
// The hybrid position-force law (§5.3.1), which mixes both kinds of cable
// in one module, is the next step (docs/control.md).
#ifndef CDRA_APP_CABLE_LOOP_H_
#define CDRA_APP_CABLE_LOOP_H_

#include "cdra/app/null_projector.h"
#include "cdra/app/parameters.h"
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

  // Clears the integrators (on enable, and on a change of mode).
  void Reset();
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

  float min_tension() const { return min_tension_; }
  float max_tension() const { return max_tension_; }

 private:
  LoopParams gains_{};
  float max_speed_ = 0.0f;
  float min_tension_ = 0.0f;
  float max_tension_ = 0.0f;
  float slew_n_per_s_ = 0.0f;
  bool taking_up_ = false;
  bool slew_primed_ = false;              // last_position_ holds outputs
  float last_position_[kMaxCables] = {};  // N, the previous Position's
  // The output toward `t` within the slew limit of cable i's last one.
  float Slew(int i, float t, float dt);
  float length_integral_[kMaxCables] = {};   // mm s
  float tension_integral_[kMaxCables] = {};  // N s
};

}  // namespace cdra::app

#endif  // CDRA_APP_CABLE_LOOP_H_
