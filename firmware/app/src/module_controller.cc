#include "cdra/app/module_controller.h"

#include <cmath>
#include <limits>

#include "cdra/app/lost_cable.h"
#include "cdra/app/null_projector.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/module_joints.h"
#include "cdra/core/stiff_tensions.h"
#include "cdra/core/tension_closure.h"

namespace cdra::app {

void ModuleController::Configure(const Parameters& p,
                                 const SetpointGenerator::Limits& limits,
                                 const hal::Encoders& encoders) {
  params_ = p;
  geometry_ = ModuleGeometryOf(p);
  units_ = CableUnits(p);
  rates_ = RateEstimator(p.filters.rate_cutoff_hz);
  tension_filter_ = CableLowPass(p.filters.tension_cutoff_hz);
  SetpointGenerator::Limits l = limits;
  l.max_cable_speed_mm_s = p.actuation.max_speed_mm_s;
  setpoint_ = SetpointGenerator(geometry_, l);
  loop_ = CableLoop(p);
  const int m = p.cables();
  if (home_cables_ != m) SetHome(encoders);
  tension_target_ = core::CableVector<float>::Zero(m);
  following_ = core::CableVector<float>::Zero(m);
  wrench_ = core::WrenchVector<float>::Zero(p.dof());
  if (known_.size() != p.dof())
    known_ = core::WrenchVector<float>::Zero(p.dof());
  feedforward_ = core::CableVector<float>::Zero(m);
  structure_lengths_ = core::CableVector<float>::Zero(0);
  level_ = p.distribution.lower_level_n;
  stiffness_ = 0.0f;
  m_ = ModuleMeasurement{};
  m_.length = HomeLengths(p);
  m_.rate = core::CableVector<float>::Zero(m);
  m_.tension = core::CableVector<float>::Zero(m);
  m_.joints = core::JointVector<float>::Zero(p.dof());
  rates_.Reset(m_.length);
  out_ = CableLoopOutput{};
  out_.tension = core::CableVector<float>::Zero(m);
  mode_ = Mode::kJointAngles;
  hold_ = false;
  take_up_ = TakeUp(p.take_up);
  feasible_ = false;
  selector_.Reset();
  hybrid_now_ = false;
  for (core::TensionBound& b : active_set_) b = core::TensionBound::kFree;
  configured_ = true;
}

void ModuleController::SetHome(const hal::Encoders& encoders) {
  home_cables_ = params_.cables();
  for (int i = 0; i < home_cables_; ++i) home_counts_[i] = encoders.Counts(i);
}

void ModuleController::SetHomeCounts(const int32_t* counts) {
  home_cables_ = params_.cables();
  // The lengths move with the zero at once, so the rates see no jump (a
  // homing sets the zero while the loops run).
  core::CableVector<float> free(home_cables_);
  for (int i = 0; i < home_cables_; ++i) {
    const float home_mm = params_.geometry.home_length_mm[i];
    free(i) = units_.FreeMm(m_.length(i), m_.tension(i)) +
              units_.LengthMm(0, counts[i], home_mm) -
              units_.LengthMm(0, home_counts_[i], home_mm);
    m_.length(i) = units_.StretchedMm(free(i), m_.tension(i));
    home_counts_[i] = counts[i];
  }
  rates_.Reset(free);
}

void ModuleController::Sense(const hal::Encoders& encoders,
                             const hal::TensionSensors& sensors, float dt) {
  const int m = params_.cables();
  core::CableVector<float> free(m);  // what the encoders count
  for (int i = 0; i < m; ++i) {
    free(i) = units_.LengthMm(encoders.Counts(i), home_counts_[i],
                              params_.geometry.home_length_mm[i]);
    m_.tension(i) = units_.SensorTension(i, sensors.Raw(i));
  }
  m_.tension = tension_filter_.Update(m_.tension, dt);
  // The rates are the drums' (free cable), what the loops damp: the stretch
  // rate would feed the tension's noise and transients back into them.
  rates_.Update(free, dt);
  m_.rate = rates_.rate();
  // The position loop and the FK want the cables' lengths (cable_units.h).
  for (int i = 0; i < m; ++i) {
    m_.length(i) = units_.StretchedMm(free(i), m_.tension(i));
  }
}

void ModuleController::EstimatePose() {
  // Without lost cables, or over the remaining ones while they can fix a
  // pose (n + 1 of them); fewer leave the last pose standing, unjudged.
  if (params_.cables() - core::CountCables(lost_) < params_.dof() + 1) {
    m_.fk_ran = false;
    return;
  }
  const core::ModuleFkResult<float> fk =
      lost_ == 0
          ? core::SolveModuleFk(geometry_, m_.length, m_.rotation)
          : core::SolveModuleFk(RemainingGeometry(geometry_, lost_),
                                RemainingValues(m_.length, lost_), m_.rotation);
  m_.fk_ran = true;
  m_.pose_known = fk.status == core::FkStatus::kOk;
  if (!m_.pose_known) {
    m_.fk_residual = std::numeric_limits<float>::infinity();
    return;
  }
  m_.rotation = fk.rotation;
  m_.joints = core::ModuleJoints(geometry_, fk.rotation);
  m_.fk_residual = fk.residual;
  measured_structure_ =
      core::Structure(geometry_, core::ComputeCables(geometry_, m_.rotation));
  DropCables(lost_, &measured_structure_);
}

void ModuleController::Engage(Mode mode) {
  mode_ = mode;
  hold_ = false;
  yielding_ = false;
  limp_ = false;
  lost_ = 0;
  setpoint_.set_lost(0);
  has_pending_joints_ = false;
  has_pending_lengths_ = false;
  // Mode -3 needs no taut cables to start: its tension loop is the take-up.
  if (mode == Mode::kCableTensions) {
    take_up_.Stop();
  } else {
    take_up_.Start();
  }
  EngageReference();
}

void ModuleController::EngageReference() {
  loop_.Reset();
  selector_.Reset();
  following_.setZero();
  if (mode_ == Mode::kJointAngles) {
    EstimatePose();
    if (m_.pose_known) {
      setpoint_.ResetJoints(m_.joints);
      return;
    }
  }
  // Cable-length reference from the measurement: modes -2 and -3 (where it
  // only serves a quick stop), and mode -1 without a pose (the FK residual
  // fault follows).
  setpoint_.ResetLengths(m_.length);
}

void ModuleController::FinishTakeUp() {
  EngageReference();
  if (hold_) return;
  int joint = -1;
  if (has_pending_joints_ && setpoint_.joint_mode()) {
    setpoint_.SetJointTarget(pending_joints_, &joint);
  }
  if (has_pending_lengths_ && mode_ == Mode::kCableLengths) {
    setpoint_.SetLengthTarget(pending_lengths_);
  }
}

void ModuleController::Hold() {
  if (hold_) return;
  hold_ = true;
  if (mode_ == Mode::kCableTensions) {
    setpoint_.ResetLengths(m_.length);
    loop_.Reset();
  } else {
    setpoint_.Hold();
  }
}

void ModuleController::Resume(Mode mode) {
  if (!hold_ || limp_ || mode != mode_ || mode == Mode::kCableTensions ||
      take_up_.active()) {
    Engage(mode);
    return;
  }
  hold_ = false;
  yielding_ = false;
}

void ModuleController::HoldLimp() {
  Hold();
  limp_ = true;
  loop_.Reset();
}

SetpointResult ModuleController::SetJointTarget(
    const core::JointVector<float>& q, int* joint,
    const core::JointVector<float>* q_dot) {
  *joint = -1;
  if (mode_ != Mode::kJointAngles || hold_) return SetpointResult::kIgnored;
  // While taking up, the latest accepted target waits for the pose.
  if (take_up_.active()) {
    const SetpointResult r = setpoint_.CheckJointTarget(q, joint);
    if (r == SetpointResult::kAccepted) {
      pending_joints_ = q;
      has_pending_joints_ = true;
    }
    return r;
  }
  if (!setpoint_.joint_mode()) return SetpointResult::kIgnored;
  if (q_dot != nullptr) return setpoint_.SetJointTarget(q, *q_dot, joint);
  return setpoint_.SetJointTarget(q, joint);
}

bool ModuleController::SetLengthTarget(const core::CableVector<float>& l) {
  if (mode_ != Mode::kCableLengths || hold_) return true;
  if (take_up_.active()) {
    if (!setpoint_.CheckLengthTarget(l)) return false;
    pending_lengths_ = l;
    has_pending_lengths_ = true;
    return true;
  }
  return setpoint_.SetLengthTarget(l);
}

void ModuleController::UpdateStiffness() {
  const float c0 = params_.distribution.lower_level_n;
  const float k_prime = params_.actuation.cable_stiffness_n;
  level_ = c0;
  stiffness_ = 0.0f;
  if (!position_control() || !(k_prime > 0.0f) ||
      structure_lengths_.size() != params_.cables()) {
    return;
  }
  const core::StiffTensions<float> s = core::TensionsForStiffness(
      structure_, wrench_, structure_lengths_, k_prime, c0, loop_.max_tension(),
      params_.distribution.stiffness_target);
  if (s.solution.status != core::TensionStatus::kOptimal) return;
  level_ = s.level;
  stiffness_ = s.stiffness;
}

void ModuleController::SetTensionTarget(const core::CableVector<float>& t) {
  if (t.size() == tension_target_.size()) tension_target_ = t;
}

void ModuleController::UpdateFeedforward() {
  const int m = params_.cables();
  const float level = level_;
  const bool was_feasible = feasible_;
  feasible_ = false;
  carrying_ = false;
  // The reference pose where there is one (mode -1), else the measured one;
  // with neither, no balance is known: uniform levels, integrate all.
  core::Mat3<float> R;
  if (setpoint_.joint_mode()) {
    R = core::ModuleRotation(geometry_, setpoint_.joints());
  } else if (m_.pose_known || take_up_.active()) {
    // Taking up without a pose: the last one found, or home, is the best
    // guess of where the slack lies.
    R = m_.rotation;
  } else {
    null_projector_ = CableProjector::Zero(m, m);
    feedforward_ = core::CableVector<float>::Constant(m, level);
    wrench_ = core::WrenchVector<float>::Zero(params_.dof());
    return;
  }
  const core::CableState<float> cables = core::ComputeCables(geometry_, R);
  structure_ = core::Structure(geometry_, cables);
  structure_lengths_ = cables.length;
  DropCables(lost_, &structure_);
  const core::StructureMatrix<float>& A = structure_;
  null_projector_ = NullProjector(A);
  // Under the hybrid law the position cables' integral action is the
  // estimate of the wrench to carry (cable_loop.h): the optimum shares it
  // among all the cables instead of leaving it to the n position cables,
  // which could only carry it down to T_min.
  wrench_ =
      hybrid_now_ ? (known_ + A * loop_.IntegralTensions(m)).eval() : known_;
  core::TensionSolution<float> optimum = core::MinimumNormTensions(
      A, wrench_, level, loop_.max_tension(), active_set_);
  // A stiffness target's level is that of the last 10 ms: where the
  // reference has moved on past it, the module's own lower level.
  const float c0 = params_.distribution.lower_level_n;
  if (optimum.status != core::TensionStatus::kOptimal && level > c0) {
    optimum = core::MinimumNormTensions(A, wrench_, c0, loop_.max_tension(),
                                        active_set_);
  }
  // Without a cable the remaining ones may need a wider spread than the
  // lower level leaves (the wrist at home: 27 to 1): down to T_min then
  // (lost_cable.h).
  if (optimum.status != core::TensionStatus::kOptimal && lost_ != 0) {
    optimum = core::MinimumNormTensions(A, wrench_, loop_.min_tension(),
                                        loop_.max_tension(), active_set_);
  }
  if (optimum.status == core::TensionStatus::kOptimal) {
    feasible_ = true;
    carrying_ = true;
    for (int i = 0; i < m; ++i) active_set_[i] = optimum.bound[i];
    feedforward_ = optimum.tensions;
  } else if (hybrid_now_ && was_feasible) {
    // The estimated wrench grew past what the cables can carry: keep the
    // last optimum and stop the integral action there (anti-windup).
    feasible_ = true;
  } else {
    feedforward_ = core::CableVector<float>::Constant(m, level);
  }
  if (params_.distribution.law == ControlLaw::kHybrid) {
    conditioning_ = static_cast<float>(selector_.Update(A).conditioning);
  }
}

core::CableVector<float> ModuleController::RigidRates(
    core::CableMask position) const {
  return core::ImpliedCableRates(MeasuredStructure(), position, m_.rate);
}

bool ModuleController::HybridNow() const {
  return params_.distribution.law == ControlLaw::kHybrid && feasible_ &&
         !take_up_.active() && conditioning_ > 0.0f && lost_ == 0;
}

void ModuleController::Drive(float dt, hal::Motors& motors) {
  if (hold_ && yielding_) FollowMeasuredPose();
  setpoint_.Step(dt);
  if (position_control()) {
    core::CableVector<float> length = m_.length;
    core::CableVector<float> rate = m_.rate;
    Neutralise(&length, &rate);
    following_ = length - setpoint_.lengths();
    UpdateFeedforward();
    hybrid_now_ = HybridNow();
    loop_.set_taking_up(take_up_.active());
    loop_.set_reference_acceleration(setpoint_.accelerations());
    if (hybrid_now_) {
      const core::CableMask position = selector_.current().mask;
      out_ = loop_.Hybrid(m_.length, m_.rate, m_.tension, setpoint_.lengths(),
                          setpoint_.rates(), feedforward_, RigidRates(position),
                          null_projector_, MeasuredStructure(), position,
                          carrying_, dt);
    } else {
      out_ =
          loop_.Position(length, rate, setpoint_.lengths(), setpoint_.rates(),
                         feedforward_, null_projector_, dt);
    }
  } else {
    hybrid_now_ = false;
    following_.setZero();
    out_ = loop_.Tension(
        m_.tension, m_.rate,
        limp_ ? core::CableVector<float>::Constant(
                    params_.cables(), params_.distribution.lower_level_n)
              : tension_target_,
        dt);
  }
  for (int i = 0; i < out_.tension.size(); ++i) {
    if ((lost_ >> i) & 1u) out_.tension(i) = 0.0f;  // unpowered
    motors.SetTorque(i, units_.MotorTorque(out_.tension(i)));
  }
  if (take_up_.Step(m_.tension, m_.rate, loop_.min_tension(), dt)) {
    FinishTakeUp();
  }
}

core::CableMask ModuleController::position_cables() const {
  if (!position_control()) return 0;
  if (hybrid_now_) return selector_.current().mask;
  return core::AllCables(params_.cables());
}

bool ModuleController::target_reached() const {
  if (take_up_.active()) return false;
  if (position_control()) {
    return setpoint_.at_target() &&
           following_.cwiseAbs().maxCoeff() <= kTargetWindowMm;
  }
  float worst = 0.0f;
  for (int i = 0; i < tension_target_.size(); ++i) {
    const float sp = core::Clamp(tension_target_(i), loop_.min_tension(),
                                 loop_.max_tension());
    worst = std::fmax(worst, std::fabs(sp - m_.tension(i)));
  }
  return worst <= kTargetWindowN;
}

bool ModuleController::limited() const {
  return out_.speed_limited || out_.tension_limited || setpoint_.limited();
}

void ModuleController::LoseCables(core::CableMask lost) {
  lost_ = static_cast<core::CableMask>(lost_ | lost);
  setpoint_.set_lost(lost_);
  EstimatePose();  // the pose of the remaining cables, at once
}

RemainingCables ModuleController::Remaining() const {
  core::StructureMatrix<float> A = measured_structure_;
  if (!(m_.fk_ran && m_.pose_known)) {
    A = structure_;
    DropCables(lost_, &A);
  }
  if (!core::IsTensionClosed(A)) return RemainingCables::kOpen;
  const core::TensionSolution<float> at_level = core::MinimumNormTensions(
      A, known_, params_.distribution.lower_level_n, loop_.max_tension());
  return at_level.status == core::TensionStatus::kOptimal
             ? RemainingCables::kHolding
             : RemainingCables::kClosedOnly;
}

void ModuleController::Neutralise(core::CableVector<float>* length,
                                  core::CableVector<float>* rate) const {
  for (int i = 0; i < length->size(); ++i) {
    if (!((lost_ >> i) & 1u)) continue;
    (*length)(i) = setpoint_.lengths()(i);
    (*rate)(i) = setpoint_.rates()(i);
  }
}

void ModuleController::FollowMeasuredPose() {
  // The integrators stay: under gravity they carry the load.
  if (setpoint_.joint_mode() && m_.pose_known) {
    setpoint_.ResetJoints(m_.joints);
  } else if (!setpoint_.joint_mode()) {
    setpoint_.ResetLengths(m_.length);
  }
}

}  // namespace cdra::app
