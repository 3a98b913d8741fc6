// One module's control, independent of the bus: sensing (encoders ->
// cable lengths and rates, tension ADCs -> tensions), the pose from the
// core's forward kinematics with its residual, the setpoints of the three
// modes of operation (0x6060), and the cable loops that turn them into
// motor torques.
//
// Modes (0x6060): -1 joint angles (IK and interpolation, setpoint.h), -2
// cable lengths, -3 cable tensions (at the setpoints of 0x2102).
//
// The position modes share the work among the cables by the law of 0x2070
// sub 2. Both start from the optimal tensions at the reference pose
// (tension_distribution.h): the minimum-norm T = A# D + N lambda (5.1) with
// every cable within [lower level (0x2070 sub 1), T_max], D the moment the
// cables must exert. The hybrid law (§5.3.1, sub 2 = 0) keeps n cables on
// position and the other m - n on tension at their optimal tensions, the
// position cables chosen to keep N_force well conditioned
// (position_cables.h), and D is the estimate its position cables' integral
// action makes of the wrench to carry (cable_loop.h); the all-position law
// (sub 2 = 1, the default) keeps every cable on position with the optimum
// at D = 0 fed forward. Taking up the slack is always all-position
// (take_up.h), and a pose without an optimum (no tensions within the bounds
// balance D) falls back to all-position on uniform levels.
#ifndef CDRA_APP_MODULE_CONTROLLER_H_
#define CDRA_APP_MODULE_CONTROLLER_H_

#include <cstdint>

#include "cdra/app/cable_loop.h"
#include "cdra/app/cable_units.h"
#include "cdra/app/lost_cable.h"
#include "cdra/app/low_pass.h"
#include "cdra/app/parameters.h"
#include "cdra/app/rate_estimator.h"
#include "cdra/app/setpoint.h"
#include "cdra/app/take_up.h"
#include "cdra/core/module.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/tension_distribution.h"
#include "cdra/core/types.h"
#include "cdra/hal/hal.h"

namespace cdra::app {

enum class Mode : int8_t {
  kJointAngles = -1,
  kCableLengths = -2,
  kCableTensions = -3,
};

// "Target reached" (statusword bit 10) windows.
inline constexpr float kTargetWindowMm = 0.5f;
inline constexpr float kTargetWindowN = 1.0f;

// What the module measures, updated by Sense and EstimatePose.
struct ModuleMeasurement {
  core::CableVector<float> length;   // mm
  core::CableVector<float> rate;     // mm/s
  core::CableVector<float> tension;  // N
  bool fk_ran = false;               // EstimatePose ran since Configure
  bool pose_known = false;           // the last FK found a pose
  core::Mat3<float> rotation = core::Mat3<float>::Identity();
  core::JointVector<float> joints;  // alpha, or (phi, theta, sigma)
  float fk_residual = 0.0f;         // mm, +inf if no pose fits
};

class ModuleController {
 public:
  // `p` must pass Validate. The encoders' current counts become the home
  // pose (§5.2.5a: the encoders are initialised with the arm in its homing
  // clamps), unless a home was captured before with the same cable count.
  void Configure(const Parameters& p, const SetpointGenerator::Limits& limits,
                 const hal::Encoders& encoders);
  bool configured() const { return configured_; }
  // Forgets the configuration (the parameters became unusable); the home
  // counts stay.
  void Unconfigure() { configured_ = false; }
  const Parameters& parameters() const { return params_; }
  const core::ModuleGeometry<float>& geometry() const { return geometry_; }
  const CableUnits& units() const { return units_; }

  // The encoders' current counts are the home pose from now on.
  void SetHome(const hal::Encoders& encoders);
  // These counts (one per cable) are the home pose from now on: a homing's
  // (homing.h), or the stored one (0x2090) of absolute encoders.
  void SetHomeCounts(const int32_t* counts);
  int32_t home_counts(int cable) const { return home_counts_[cable]; }

  // Reads encoders and tension sensors; dt is the time since the last call.
  // The tensions are the calibrated sensor signal (0x2040, 0x2041) through
  // the low-pass of 0x2081 sub 1, the one tension signal of the module: the
  // tension loop, the take-up, the fault checks and the telemetry all see
  // it (a cut-off of tens of Hz delays it by a few ms, well within the
  // tension faults' 50 ms persistence).
  void Sense(const hal::Encoders& encoders, const hal::TensionSensors& sensors,
             float dt);
  // The pose from the lengths by the core's FK (module_fk.h).
  void EstimatePose();
  const ModuleMeasurement& measurement() const { return m_; }

  // Starts controlling in `mode` from the measured state: the references
  // are the measured pose or lengths, the loops' integrators cleared. The
  // position modes take up the slack first (take_up.h), and then start
  // again from the taut cables.
  void Engage(Mode mode);
  // Whether a position mode is still taking up the slack.
  bool taking_up() const { return take_up_.active(); }
  Mode mode() const { return mode_; }
  // Quick stop: hold the cables where the reference is now (in mode -3,
  // where the measured lengths are), under position control; while taking
  // up, then where the taut cables are.
  void Hold();
  // The end of a quick stop (CiA 402 transition 16): in `mode`, from where
  // the hold is. A position mode goes on from the held reference with the
  // loops as they are, taking setpoints again: starting afresh (Engage)
  // would clear the integrators that carry a load and re-reference at the
  // measured pose, and a loaded module would sag. Otherwise (another mode,
  // mode -3, no hold, still taking up) it engages afresh.
  void Resume(Mode mode);

  // Setpoints; see SetpointGenerator. Ignored outside their mode. While
  // taking up, the latest accepted one is started once the cables are taut
  // (so that a setpoint sent with the enable is not lost).
  // With q_dot (rad/s, 0x2120) the reference follows a Hermite segment.
  SetpointResult SetJointTarget(
      const core::JointVector<float>& q, int* joint,
      const core::JointVector<float>* q_dot = nullptr);
  bool SetLengthTarget(const core::CableVector<float>& l);
  // Tension setpoints (mode -3).
  void SetTensionTarget(const core::CableVector<float>& t);
  void set_interpolation(float seconds) {
    setpoint_.set_interpolation(seconds);
  }

  // One control step of dt seconds: advances the reference, runs the loops
  // and commands every motor.
  void Drive(float dt, hal::Motors& motors);

  const SetpointGenerator& setpoint() const { return setpoint_; }
  const CableLoopOutput& output() const { return out_; }
  // l - l_ref of every cable (position control), else zeros.
  const core::CableVector<float>& following() const { return following_; }
  bool position_control() const {
    return (mode_ != Mode::kCableTensions || hold_) && !limp_;
  }
  // The feed-forward of the last position step (N): the optimal tensions,
  // when distribution_feasible().
  const core::CableVector<float>& feedforward() const { return feedforward_; }
  bool distribution_feasible() const { return feasible_; }
  // D of the last optimum (N mm, the module's DOF entries): the moment the
  // cables exert, the hybrid law's estimate of the wrench to carry.
  const core::WrenchVector<float>& wrench() const { return wrench_; }
  // The known part of D (N mm, the module's DOF entries, base axes): the
  // moment the cables must exert to balance the loads the module knows of
  // (gravity of the distal links, the payload), i.e. minus the loads'
  // moment about the joint centre. Both laws add it to D; zero until set.
  void set_known_moment(const core::WrenchVector<float>& d) { known_ = d; }
  const core::WrenchVector<float>& known_moment() const { return known_; }
  // The cables under position control in the last step (bit i: cable i): n
  // of them under the hybrid law, all m under the all-position law or while
  // taking up, none in mode -3.
  core::CableMask position_cables() const;
  // The conditioning of N_force for the hybrid law's choice, 0 to 1
  // (position_cables.h); 0 when the last step was not hybrid.
  float conditioning() const { return hybrid_now_ ? conditioning_ : 0.0f; }
  // The stiffness of §4.4 at the optimum (stiff_tensions.h): the level the
  // optimum takes (0x2070 sub 1, raised for a stiffness target, sub 3) and
  // K's smallest eigenvalue there (N mm/rad), from the reference pose's A
  // and the last wrench. At 100 Hz, beside EstimatePose; 0 with rigid
  // cables (k' = 0: no stiffness model) or outside a position mode.
  void UpdateStiffness();
  float stiffness() const { return stiffness_; }
  float stiffness_level() const { return stiffness_ > 0.0f ? level_ : 0.0f; }
  bool target_reached() const;
  bool limited() const;

  // Lost cables (lost_cable.h): from now on the module runs on the others:
  // the optimum over the remaining columns of A, every remaining cable on
  // position (the hybrid law's choice is not made without a cable), the
  // lost ones unpowered and out of the loops, the FK over the remaining
  // cables, setpoints checked for closure on them. A fresh Engage (a new
  // enable) forgets them.
  void LoseCables(core::CableMask lost);
  core::CableMask lost_cables() const { return lost_; }
  // What the remaining cables can do at the measured pose (the reference's
  // while no pose is known), lost_cable.h.
  RemainingCables Remaining() const;
  // A at the measured pose, the lost cables' columns zero (collision.h).
  const core::StructureMatrix<float>& measured_structure() const {
    return measured_structure_;
  }
  // In a hold (quick stop), whether the reference follows the measured
  // pose (a collision's yield, collision.h) instead of staying; Resume and
  // Engage end it.
  void set_yielding(bool yielding) { yielding_ = yielding; }
  // In a hold, every remaining cable on its tension loop at the lower level
  // instead of on position: the module goes limp but taut (a lost cable
  // whose remaining cables cannot hold the pose, lost_cable.h). Resume and
  // Engage end it.
  void HoldLimp();
  bool limp() const { return limp_; }
  bool yielding() const { return yielding_; }

 private:
  // The loops' inputs of the lost cables made neutral (no error, no rate),
  // so that they neither act nor clip; their outputs are then dropped.
  void Neutralise(core::CableVector<float>* length,
                  core::CableVector<float>* rate) const;
  // The hold follows the measured pose (yield).
  void FollowMeasuredPose();
  Parameters params_{};
  core::ModuleGeometry<float> geometry_;
  CableUnits units_;
  RateEstimator rates_;
  CableLowPass tension_filter_;
  SetpointGenerator setpoint_;
  CableLoop loop_;
  bool configured_ = false;
  int32_t home_counts_[kMaxCables] = {};
  int home_cables_ = 0;
  // The optimal tensions, the null projector and, under the hybrid law, the
  // position cables at the reference pose.
  void UpdateFeedforward();
  // Whether this step runs the hybrid law (after UpdateFeedforward).
  bool HybridNow() const;
  // The rates the platform's measured motion gives every cable, from the
  // position cables' measured rates (position_cables.h).
  core::CableVector<float> RigidRates(core::CableMask position) const;
  // A at the measured pose, or at the reference pose while none is known:
  // on a fast move the platform lags the reference by tens of degrees, and
  // the reference's A would map rates and moments for the wrong pose.
  const core::StructureMatrix<float>& MeasuredStructure() const {
    return m_.pose_known ? measured_structure_ : structure_;
  }
  // The references from the measured state, the integrators cleared.
  void EngageReference();
  // The end of the take-up: the references again from the now taut cables,
  // then the pending setpoint.
  void FinishTakeUp();

  ModuleMeasurement m_;
  Mode mode_ = Mode::kJointAngles;
  bool hold_ = false;
  TakeUp take_up_;
  core::JointVector<float> pending_joints_;
  core::CableVector<float> pending_lengths_;
  bool has_pending_joints_ = false;
  bool has_pending_lengths_ = false;
  core::CableVector<float> tension_target_;
  core::CableVector<float> following_;
  core::CableVector<float> feedforward_;
  CableProjector null_projector_;
  core::StructureMatrix<float> structure_;      // A at the reference pose
  core::CableVector<float> structure_lengths_;  // the lengths there (mm)
  float level_ = 0.0f;      // the optimum's lower level (UpdateStiffness)
  float stiffness_ = 0.0f;  // lambda_min(K) at the optimum, N mm/rad
  // A at the measured pose, updated with it by EstimatePose (100 Hz), not
  // at every control step.
  core::StructureMatrix<float> measured_structure_;
  bool feasible_ = false;
  bool carrying_ = false;  // this step's optimum carries wrench_
  core::WrenchVector<float> wrench_;
  core::WrenchVector<float> known_;
  core::PositionCableSelector selector_;
  float conditioning_ = 0.0f;
  bool hybrid_now_ = false;  // the last Drive ran the hybrid law
  // The last optimum's active set, tried first at the next step (the
  // reference moves little in 1 ms).
  core::TensionBound active_set_[core::kMaxCables] = {};
  CableLoopOutput out_;
  core::CableMask lost_ = 0;
  bool yielding_ = false;
  bool limp_ = false;
};

}  // namespace cdra::app

#endif  // CDRA_APP_MODULE_CONTROLLER_H_
