// Homing (thesis §5.2.5a): CiA 402 homing mode (0x6060 = 6) with the
// manufacturer method -1 (0x6098), "home on the tension equilibrium".
//
// The thesis homes the prototype with clamps that hold the shoulder and
// wrist in their home pose and a hard stop for the elbow, but notes that the
// clamps leave the twist sigma uncertain; the encoders are then initialised
// so that the cables have their home lengths. Here the drive pulls every
// cable with the home tensions: the minimum-norm tensions at R = I (§5.3.1,
// (5.1)) within [lower level (0x2070 sub 1), command maximum] for a moment
// D. For a spherical module D = 0: the tensions balance at the home pose
// (A(I) T = 0, (4.1)), and that balance is stable in the twist, so the twist
// the clamps cannot fix settles there; the tilt is not stable under constant
// tensions and is the clamps' job. The elbow's balance at alpha = 0 is
// stable only within about 0.1 rad, so its D presses it against its hard
// stop (alpha = 0, on the side of negative alpha) instead.
//
// Once every cable length has stayed within kSettleBandMm for kSettleS, each
// encoder's count is taken as its cable's home count: the cable lengths are
// then the home lengths (0x2016). Before the home is set, the lengths by
// that zero are checked for consistency over kVerifyS more: the forward
// kinematics (§3.2.1a, §3.3.1a) must fit them within the FK residual limit
// (0x2060 sub 4), i.e. the redundant cables agree with the others (home
// lengths that do not belong to the geometry, a platform still moving).
// Otherwise the home is refused and the previous one stays.
//
// The clamps hold the module near home, so a homing corrects a few mm of
// cable; a cable that travels more than kMaxTravelMm means the module is
// not held (a spherical module without its clamps topples, and could come
// to rest where every check passes): the homing stops there, no home.
//
// Pure logic: the application (app.h) feeds the measurements every control
// step, applies the tensions and commits the counts.
#ifndef CDRA_APP_HOMING_H_
#define CDRA_APP_HOMING_H_

#include <cstdint>

#include "cdra/app/module_controller.h"
#include "cdra/app/parameters.h"
#include "cdra/core/types.h"
#include "cdra/hal/hal.h"

namespace cdra::app {

// 0x6060: the CiA 402 homing mode; 0x6098: the one method.
inline constexpr int8_t kHomingModeOfOperation = 6;
inline constexpr int8_t kHomingMethodTensionEquilibrium = -1;

// 0x2092 sub 1.
enum class HomingState : uint8_t {
  kNone = 0,
  kInProgress = 1,
  kAttained = 2,
  kRefused = 3,     // FK residual above the limit: home unchanged
  kNotSettled = 4,  // no rest within kTimeoutS: home unchanged
  kInterrupted = 5,
  kTooFar = 6,  // a cable travelled over kMaxTravelMm: home unchanged
};

class Homing {
 public:
  // At rest: every length within this band (mm, about 13 encoder counts)
  // for kSettleS. A band, not a rate: the encoder-derived rates of a resting
  // cable flicker by a count per step.
  static constexpr float kSettleBandMm = 0.05f;
  static constexpr float kSettleS = 0.5f;
  static constexpr float kVerifyS = 0.2f;
  static constexpr float kTimeoutS = 20.0f;
  static constexpr float kMaxTravelMm = 20.0f;
  // The elbow's moment into its hard stop (N mm, about -y): a few times
  // what the home tensions' imbalance over 0.1 rad amounts to.
  static constexpr float kHardStopMomentNmm = -500.0f;

  // The home tensions of a configured controller's module (N): the
  // minimum-norm tensions at R = I, or the uniform lower level if there are
  // none (the lower level then pulls the module towards a pose near home).
  static core::CableVector<float> HomeTensions(const ModuleController& c);

  HomingState state() const { return state_; }
  bool in_progress() const { return state_ == HomingState::kInProgress; }
  // The FK residual of the last check (mm), 0 before one.
  float residual_mm() const { return residual_mm_; }
  // The home counts found (valid once attained).
  const int32_t* counts() const { return candidate_; }

  // Starts a homing (the controller already pulls with HomeTensions).
  void Start();
  // Ends a homing in progress without a home (the host cleared controlword
  // bit 4, left homing mode, or the drive left operation enabled).
  void Interrupt();
  // One control step of dt seconds, after Sense. Returns true on the step
  // that attains the home: counts() then holds it.
  bool Step(const ModuleController& c, const hal::Encoders& encoders, float dt);

 private:
  enum class Phase : uint8_t { kSettling, kVerifying };
  void RestartWindow(const ModuleMeasurement& m);
  // The FK residual of the lengths `encoders` give with the candidate zero.
  float CheckResidual(const ModuleController& c,
                      const hal::Encoders& encoders) const;

  HomingState state_ = HomingState::kNone;
  Phase phase_ = Phase::kSettling;
  float elapsed_s_ = 0.0f;
  float window_s_ = 0.0f;
  float residual_mm_ = 0.0f;
  float window_start_mm_[kMaxCables] = {};
  float origin_mm_[kMaxCables] = {};  // the lengths at the first step
  int32_t candidate_[kMaxCables] = {};
};

}  // namespace cdra::app

#endif  // CDRA_APP_HOMING_H_
