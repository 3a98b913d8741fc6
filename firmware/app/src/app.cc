#include "cdra/app/app.h"

#include <cstring>
#include <limits>

#include "cdra/app/faults.h"

namespace cdra::app {
namespace {

uint32_t FloatBits(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  return u;
}

// The time since the previous control step, bounded so that a stalled main
// loop (a debugger, a slow VM) neither divides by ~0 nor feeds the rate
// estimates one huge step.
float StepSeconds(uint64_t now_us, uint64_t last_us, uint32_t period_us) {
  const uint64_t lo = period_us / 4 + 1;
  const uint64_t hi = uint64_t{period_us} * 10;
  uint64_t dt =
      last_us == 0 || now_us <= last_us ? period_us : now_us - last_us;
  dt = dt < lo ? lo : (dt > hi ? hi : dt);
  return static_cast<float>(dt) * 1e-6f;
}

}  // namespace

App::App(const hal::Board& board, const AppConfig& config)
    : board_(board),
      config_(config),
      persistence_(board.storage),
      node_(board.can, board.clock, config.node_id, dictionary_.od(), this,
            &persistence_),
      scheduler_(board.clock),
      control_task_(*this, &App::ControlStep),
      housekeeping_task_(*this, &App::Housekeeping) {}

void App::Start() {
  node_.Start();  // loads the parameters: OnReset(kNode)
  WriteLoopPeriods();
  drive_.InitialisationDone();
  control_task_id_ = scheduler_.Add(&control_task_, config_.control_period_us);
  scheduler_.Add(&housekeeping_task_, config_.housekeeping_period_us);
  started_ = true;
  WriteStatus();
}

void App::Step() {
  node_.Poll();
  scheduler_.Poll();
}

// --- CANopen hooks ---------------------------------------------------------

void App::OnReset(canopen::ResetKind kind) {
  od::Storage& v = values();
  if (kind == canopen::ResetKind::kNode) {
    // Factory geometry for an unconfigured module (EDS comment: geometry
    // defaults are 0; the embedded arm, chosen by node id, fills them).
    if (v.module.joint_type == static_cast<uint8_t>(JointType::kUnconfigured)) {
      ModuleParams module{};
      GeometryParams geometry{};
      if (DefaultModule(config_.node_id, &module, &geometry)) {
        WriteModule(module, geometry, &v);
      }
    }
    if (persistence_.last_load() == ParameterStore::LoadResult::kCorrupt) {
      node_.RaiseError(kEmcyStorageInvalid, kEmcyStorageInvalidRegister);
    }
  }
  // A reset restarts the EMCY service, so the drive starts afresh too:
  // drives off, nothing latched, conditions re-evaluated at the next step.
  drive_ = DriveStateMachine{};
  if (started_) drive_.InitialisationDone();
  engaged_count_ = 0;
  reported_ = 0;
  heartbeat_fault_ = false;
  joint_rates_fresh_ = false;
  WriteLoopPeriods();
  estop_ = false;
  Reconfigure();
  ConfigurePeers();
}

// 0x2085: what the tasks run at, read-only (docs/control.md, Loop rates).
void App::WriteLoopPeriods() {
  od::Storage& v = values();
  v.loop_periods.control_period = config_.control_period_us;
  v.loop_periods.housekeeping_period = config_.housekeeping_period_us;
}

void App::OnSync(uint8_t /*counter*/) {
  UpdateKnownMoment();
  od::Storage& v = values();
  if (v.capture_control != 1 || !controller_.configured()) return;
  const ModuleMeasurement& m = controller_.measurement();
  for (int i = 0; i < kMaxCables; ++i) {
    v.captured_cable_length[i] = i < m.length.size() ? m.length(i) : 0.0f;
  }
  v.capture_control = 2;
}

void App::OnRpdoWritten(size_t pdo) {
  const od::Storage& v = values();
  const uint64_t now_us = board_.clock.NowMicros();
  switch (pdo) {
    case 0:  // RPDO1 (cdra.eds): controlword, joint angle setpoints
      ApplyControlword();
      ApplyJointSetpoint();
      return;
    case 1: {  // RPDO2, RPDO3: a peer's TPDO1 (known_moment.h)
      const auto& s = v.peer_joint_state_1;
      const int16_t a[3] = {s.peer_1_joint_angle_1, s.peer_1_joint_angle_2,
                            s.peer_1_joint_angle_3};
      known_moment_.OnPeer(0, a, now_us);
      return;
    }
    case 2: {
      const auto& s = v.peer_joint_state_2;
      const int16_t a[3] = {s.peer_2_joint_angle_1, s.peer_2_joint_angle_2,
                            s.peer_2_joint_angle_3};
      known_moment_.OnPeer(1, a, now_us);
      return;
    }
    case kJointRatePdo:  // RPDO4: the joint rates for the joint setpoint of
      // the same SYNC; the node writes it before RPDO1 (node.cc).
      joint_rates_fresh_ = true;
      return;
    default:
      return;
  }
}

// The host is gone (the node has raised EMCY 0x8130 and takes the NMT
// reaction of 0x1029 sub 1 next): the drive's reaction is 0x6007's, read
// now, so that a value written at any time applies to the next loss.
void App::OnHeartbeatLost(uint8_t /*node_id*/) {
  const auto option =
      static_cast<AbortConnectionOption>(values().abort_connection_option_code);
  heartbeat_fault_ = option == AbortConnectionOption::kFault;
  ReportFaults(drive_.AbortConnection(option));
  WriteStatus();
}

// The fault's cause is gone, so a fault reset clears it now; a drive that
// quick-stopped stays holding until the host enables it again.
void App::OnHeartbeatResumed(uint8_t /*node_id*/) { heartbeat_fault_ = false; }

canopen::SdoAbort App::OnSdoWrite(const canopen::OdEntry& entry,
                                  const uint8_t* data, size_t size) {
  if (IsConfigurationIndex(entry.index) && drive_.DrivesEnabled()) {
    return canopen::SdoAbort::kDeviceState;
  }
  // Enumerations the dictionary's limits do not capture (errors.yaml
  // invalid_value): capture control is armed (1) or cleared (0) by the host,
  // 2 is the node's; the joint type is 0, 1 or 3, never 2.
  if (entry.index == od::kCaptureControlIndex && size >= 1 && data[0] > 1) {
    return canopen::SdoAbort::kInvalidValue;
  }
  if (entry.index == od::kModuleIndex && entry.subindex == 1 && size >= 1 &&
      data[0] == 2) {
    return canopen::SdoAbort::kInvalidValue;
  }
  // Modes of operation: -3..-1 and 6 (homing); 0..5 are CiA 402 modes this
  // drive does not have.
  if (entry.index == od::kModesOfOperationIndex && size >= 1 &&
      static_cast<int8_t>(data[0]) >= 0 &&
      static_cast<int8_t>(data[0]) < kHomingModeOfOperation) {
    return canopen::SdoAbort::kInvalidValue;
  }
  return canopen::SdoAbort::kNone;
}

void App::OnObjectWritten(const canopen::OdEntry& entry) {
  switch (entry.index) {
    case od::kControlwordIndex:
      ApplyControlword();
      return;
    case od::kJointAngleSetpointIndex:
      ApplyJointSetpoint();
      return;
    case od::kJointVelocitySetpointIndex:
      joint_rates_fresh_ = true;
      return;
    case od::kCableLengthSetpointIndex:
      ApplyLengthSetpoint();
      return;
    case od::kCableTensionSetpointIndex:
      ApplyTensionSetpoint();
      return;
    case od::kModesOfOperationIndex:
      // Leaving homing mode ends a homing; a change of mode while enabled
      // starts the new mode from where the module is.
      if (!HomingMode()) homing_.Interrupt();
      if (HomingMode() != homing_gains_) Reconfigure();
      if (drive_.state() == DriveState::kOperationEnabled &&
          controller_.configured()) {
        controller_.Engage(RequestedMode());
      }
      ApplyTensionSetpoint();  // homing mode's own tensions, or 0x2102
      WriteHome();
      return;
    case od::kCommunicationCyclePeriodIndex:
      ApplyInterpolationPeriod();
      return;
    case od::kRpdo2CommunicationParameterIndex:
    case od::kRpdo3CommunicationParameterIndex:
    case od::kPeerTimeoutIndex:
      ConfigurePeers();
      return;
    default:
      if (IsConfigurationIndex(entry.index)) Reconfigure();
      if (entry.index == od::kModuleIndex) ConfigurePeers();
      return;
  }
}

// --- Parameters and setpoints ---------------------------------------------

void App::Reconfigure() {
  Parameters p = ReadParameters(values());
  // Homing pulls against the clamps: a stiffer load than the free platform
  // the tension gain of 0x2050 is tuned for (0x2093).
  homing_gains_ = HomingMode();
  if (homing_gains_) p.loop.tension_kp = values().homing_tension_gain;
  param_error_ = Validate(p);
  drive_.set_enable_allowed(param_error_ == ParamError::kOk);
  if (param_error_ != ParamError::kOk) {
    controller_.Unconfigure();
    return;
  }
  SetpointGenerator::Limits limits;
  limits.max_joint_rate_rad_s = config_.max_joint_rate_rad_s;
  controller_.Configure(p, limits, board_.encoders);
  // A stored home (absolute encoders: the counts mean the same pose after a
  // power cycle); otherwise the counts at power-on stay the home.
  const od::Storage& v = values();
  if (v.home_status == 1) controller_.SetHomeCounts(v.home_encoder_counts);
  homing_.Interrupt();
  WriteHome();
  safety_ = SafetyMonitor(p);
  lost_detector_ = LostCableDetector(p);
  collision_ = CollisionMonitor(p);
  ApplyInterpolationPeriod();
  ApplyTensionSetpoint();
}

void App::ConfigurePeers() {
  od::Storage& v = values();
  const int role = v.module.role;
  const int self =
      role >= 1 && role <= core::kModuleCount ? role - 1 : -1;  // roster index
  uint32_t* cob[kPeerSlots] = {
      &v.rpdo2_communication_parameter.cob_id_used_by_rpdo,
      &v.rpdo3_communication_parameter.cob_id_used_by_rpdo};
  int peer[kPeerSlots] = {-1, -1};
  bool filled = false;
  for (int k = 0; k < kPeerSlots; ++k) {
    if (*cob[k] == kCobIdNotConfigured) {
      *cob[k] = RosterPeerCobId(self, k);
      filled = true;
    }
    const bool valid = (*cob[k] & kCobIdNotConfigured) == 0;
    peer[k] = valid ? RosterModuleOfTpdo1(*cob[k] & 0x7FFu) : -1;
  }
  // The node read the PDOs' parameters before this reset hook (SDO writes
  // of them it applies itself).
  if (filled) node_.ConfigurePdos();
  known_moment_.Configure(self, peer, uint32_t{v.peer_timeout} * 1000u);
}

void App::UpdateKnownMoment() {
  od::Storage& v = values();
  const bool own_known =
      controller_.configured() && controller_.measurement().pose_known;
  const int16_t own[3] = {v.joint_angle[0], v.joint_angle[1], v.joint_angle[2]};
  const KnownMoment::Output out = known_moment_.Update(
      own, own_known, v.payload_mass, v.gravity_compensation == 1,
      board_.clock.NowMicros());
  const bool fits =
      controller_.configured() && out.d.size() == controller_.geometry().dof();
  if (fits) controller_.set_known_moment(out.d);
  for (int k = 0; k < 3; ++k) {
    v.known_moment[k] = fits && k < out.d.size() ? out.d(k) : 0.0f;
  }
  v.known_moment_status = out.status;
}

bool App::HomingMode() const {
  return dictionary_.values().modes_of_operation == kHomingModeOfOperation;
}

Mode App::RequestedMode() const {
  const int8_t mode = dictionary_.values().modes_of_operation;
  if (mode == kHomingModeOfOperation) return Mode::kCableTensions;
  if (mode == static_cast<int8_t>(Mode::kCableLengths)) {
    return Mode::kCableLengths;
  }
  if (mode == static_cast<int8_t>(Mode::kCableTensions)) {
    return Mode::kCableTensions;
  }
  return Mode::kJointAngles;
}

void App::ApplyControlword() {
  drive_.WriteControlword(values().controlword);
  ReportFaults(drive_.TakeRefused());
  ApplyHomingStart(values().controlword);
  // A fault reset ends the EMCY of every fault it cleared (the node sends
  // the error reset once none is active).
  ClearReportedFaults(static_cast<FaultSet>(reported_ & ~drive_.latched()));
  // Entering Operation enabled starts the references now, so that
  // setpoints arriving in the same RPDO are not lost.
  if (drive_.DrivesEnabled() && controller_.configured() &&
      drive_.enable_count() != engaged_count_) {
    Engage();
  }
  WriteStatus();
}

void App::ApplyJointSetpoint() {
  if (drive_.state() != DriveState::kOperationEnabled ||
      !controller_.configured()) {
    return;
  }
  const int dof = controller_.parameters().dof();
  const core::JointVector<float> q = JointSetpoint(values(), dof);
  // Joint rates written since the last setpoint go with this one (a
  // Hermite segment); a setpoint without is approached linearly.
  const core::JointVector<float> q_dot = JointRateSetpoint(values(), dof);
  const bool with_rates = joint_rates_fresh_;
  joint_rates_fresh_ = false;
  int joint = -1;
  switch (
      controller_.SetJointTarget(q, &joint, with_rates ? &q_dot : nullptr)) {
    case SetpointResult::kAccepted:
      node_.ClearError(kEmcySetpointRejected);
      return;
    case SetpointResult::kOutOfLimits:
    case SetpointResult::kNotTensionClosed: {
      // Item: the joint out of its limits; 0 (value NaN) when no single
      // joint is to blame, i.e. the pose is not tension-closed.
      const float value =
          joint >= 0 ? q(joint) : std::numeric_limits<float>::quiet_NaN();
      node_.RaiseError(kEmcySetpointRejected, kEmcySetpointRejectedRegister,
                       static_cast<uint8_t>(joint + 1), FloatBits(value));
      return;
    }
    case SetpointResult::kIgnored:
      return;
  }
}

void App::ApplyLengthSetpoint() {
  if (drive_.state() != DriveState::kOperationEnabled ||
      !controller_.configured()) {
    return;
  }
  controller_.SetLengthTarget(
      LengthSetpoint(values(), controller_.parameters().cables()));
}

void App::ApplyTensionSetpoint() {
  if (!controller_.configured()) return;
  controller_.SetTensionTarget(
      HomingMode()
          ? Homing::HomeTensions(controller_)
          : TensionSetpoint(values(), controller_.parameters().cables()));
}

void App::ApplyHomingStart(uint16_t controlword) {
  const bool bit = (controlword & kCwHomingStart) != 0;
  const bool rising = bit && !homing_start_bit_;
  homing_start_bit_ = bit;
  if (!bit) {
    homing_.Interrupt();
  } else if (rising && HomingMode() && controller_.configured() &&
             drive_.state() == DriveState::kOperationEnabled) {
    homing_.Start();
  }
  WriteHome();
}

void App::StepHoming(float dt) {
  // Only while the drive pulls in homing mode: a fault, quick stop or
  // disable ends the homing without a home.
  if (!homing_.in_progress()) return;
  if (drive_.state() != DriveState::kOperationEnabled || !HomingMode() ||
      !controller_.configured()) {
    homing_.Interrupt();
    WriteHome();
    return;
  }
  if (homing_.Step(controller_, board_.encoders, dt)) {
    controller_.SetHomeCounts(homing_.counts());
    od::Storage& v = values();
    for (int i = 0; i < kMaxCables; ++i) {
      v.home_encoder_counts[i] =
          i < controller_.parameters().cables() ? homing_.counts()[i] : 0;
    }
    v.home_status = 1;
  }
  if (!homing_.in_progress()) WriteHome();
}

void App::WriteHome() {
  od::Storage& v = values();
  v.homing_result.state = static_cast<uint8_t>(homing_.state());
  v.homing_result.fk_residual = homing_.residual_mm();
}

void App::ApplyInterpolationPeriod() {
  // 0x1006 is the host's SYNC period; without SYNC (0) a setpoint is
  // approached within one control period, under the rate limits.
  const uint32_t us = values().communication_cycle_period;
  const uint32_t period = us > 0 ? us : config_.control_period_us;
  controller_.set_interpolation(static_cast<float>(period) * 1e-6f);
}

// --- Tasks -----------------------------------------------------------------

void App::ControlStep(uint64_t now_us, uint32_t period_us) {
  const float dt = StepSeconds(now_us, last_control_us_, period_us);
  last_control_us_ = now_us;
  SafetyInputs in;
  in.heartbeat_fault = heartbeat_fault_;
  // The scheduler counted this step's missed periods before running it.
  const uint32_t overruns = scheduler_.Stats(control_task_id_).overruns;
  in.missed_periods = overruns - control_overruns_;
  control_overruns_ = overruns;
  FaultSet present = 0;
  if (controller_.configured()) {
    controller_.Sense(board_.encoders, board_.tension, dt);
    const ModuleMeasurement& m = controller_.measurement();
    in.drives_on = drive_.DrivesEnabled();
    in.operation_enabled = drive_.state() == DriveState::kOperationEnabled;
    in.position_control = controller_.position_control();
    // An enable not yet engaged (Actuate) takes up first too.
    in.taking_up = controller_.taking_up() ||
                   (in.drives_on && drive_.enable_count() != engaged_count_);
    in.tension = &m.tension;
    in.following = &controller_.following();
    // In homing mode the pose is what the homing finds, not yet one to
    // judge: no joint limits, and the FK residual is the homing's check
    // (a refused home, not a fault).
    in.pose_known = m.fk_ran && !HomingMode();
    in.fk_residual = m.fk_residual;
    in.joints = m.pose_known ? &m.joints : nullptr;
    // One cable at a time: without it the margins are gone (the remaining
    // cables may swing slack and be wound in), so a further slack cable is
    // the tension_low fault.
    const core::CableMask lost = controller_.lost_cables();
    const bool taut = in.drives_on && !in.taking_up;
    const core::CableMask fresh =
        lost_detector_.Update(m.tension, controller_.following(), lost,
                              taut && in.position_control && lost == 0, dt);
    in.lost = static_cast<core::CableMask>(lost | fresh);
    in.winding = lost_detector_.winding();
    in.closed = lost == 0 || lost_holding_;
    present = safety_.Check(in, dt);
    if (fresh != 0 && present == 0) LoseCables(fresh);
    // Limp, the module rests where its cables pull it (a joint stop's
    // moment is expected there).
    CheckCollision(taut && in.pose_known && m.pose_known && !controller_.limp(),
                   dt);
    WriteCableTelemetry(m, &values());
    StepHoming(dt);
  } else if (in.heartbeat_fault) {
    // Without parameters there are no thresholds: only the inputs that
    // need none.
    present |= kFaultHeartbeat;
  }
  ApplyEStop(board_.estop.Asserted());
  ReportFaults(drive_.Update(present));
  Actuate(dt);
  WriteStatus();
}

void App::Housekeeping(uint64_t /*now_us*/, uint32_t /*period_us*/) {
  if (!controller_.configured()) return;
  controller_.EstimatePose();
  controller_.UpdateStiffness();
  WritePoseTelemetry(controller_.measurement(), &values());
  WriteDistributionTelemetry(controller_, &values());
  WriteSafetyTelemetry(controller_.lost_cables(), collision_.estimate(),
                       &values());
}

void App::Actuate(float dt) {
  if (!drive_.DrivesEnabled() || !controller_.configured()) {
    board_.motors.DisableAll();
    return;
  }
  if (drive_.enable_count() != engaged_count_) Engage();
  if (drive_.QuickStopActive()) controller_.Hold();
  controller_.Drive(dt, board_.motors);
  ++driven_steps_;
}

// An enable from Quick stop active (16) goes on from the hold, without a
// jump: after a lost host, the next host takes the module from there. Any
// other starts at the measured state.
void App::Engage() {
  engaged_count_ = drive_.enable_count();
  if (drive_.resumed_from_quick_stop()) {
    controller_.Resume(RequestedMode());
  } else {
    controller_.Engage(RequestedMode());
  }
  // A fresh enable forgets the lost cables (module_controller.h).
  if (controller_.lost_cables() == 0) {
    lost_holding_ = true;
    node_.ClearError(kEmcyCableLost);
    node_.ClearError(kEmcyCableLostNoClosure);
  }
}

void App::ApplyEStop(bool pressed) {
  drive_.set_enable_inhibited(pressed);
  if (pressed && !estop_) {
    node_.RaiseError(kEmcyEstop, kEmcyEstopRegister);
  } else if (!pressed && estop_) {
    node_.ClearError(kEmcyEstop);
  }
  estop_ = pressed;
  // Every step while pressed: from Operation enabled the quick stop (11),
  // from Ready to switch on or Switched on to Switch on disabled (7, 10).
  if (pressed) drive_.RequestQuickStop(kEmcyEstop);
}

// Degraded mode where the remaining cables hold the module, else a quick
// stop with the remaining cables held (lost_cable.h): on position where
// they are not closed (the load may be their antagonist), limp on their
// tension loops where they are closed only at a spread the loops cannot
// hold (a position hold there drives the module into its limits).
void App::LoseCables(core::CableMask fresh) {
  controller_.LoseCables(fresh);
  const RemainingCables remaining = controller_.Remaining();
  lost_holding_ = remaining == RemainingCables::kHolding;
  const uint16_t code =
      lost_holding_ ? kEmcyCableLost : kEmcyCableLostNoClosure;
  const uint8_t bits =
      lost_holding_ ? kEmcyCableLostRegister : kEmcyCableLostNoClosureRegister;
  for (int i = 0; i < kMaxCables; ++i) {
    if (!((fresh >> i) & 1u)) continue;
    node_.RaiseError(code, bits, static_cast<uint8_t>(i + 1),
                     FloatBits(lost_detector_.travel_mm(i)));
  }
  if (!lost_holding_ && drive_.RequestQuickStop(code) &&
      remaining == RemainingCables::kClosedOnly) {
    controller_.HoldLimp();
  }
  WriteSafetyTelemetry(controller_.lost_cables(), collision_.estimate(),
                       &values());
}

void App::CheckCollision(bool armed, float dt) {
  // The moment the law expects its cables to exert: under the hybrid law
  // its D (the known moment and the position cables' estimate), else the
  // known moment (both are wrench() in a position mode).
  const core::WrenchVector<float>& expected = controller_.position_control()
                                                  ? controller_.wrench()
                                                  : controller_.known_moment();
  const bool fresh = collision_.Update(controller_.measured_structure(),
                                       controller_.measurement().tension,
                                       expected, armed && !HomingMode(), dt);
  const CollisionReaction reaction =
      controller_.parameters().safety.collision_reaction;
  if (fresh && reaction != CollisionReaction::kNone) {
    node_.RaiseError(kEmcyCollision, kEmcyCollisionRegister, 0,
                     FloatBits(collision_.magnitude()));
    if (drive_.RequestQuickStop(kEmcyCollision)) {
      controller_.Hold();
      controller_.set_yielding(reaction == CollisionReaction::kYield);
    }
  } else if (!collision_.colliding()) {
    node_.ClearError(kEmcyCollision);
  }
}

void App::ReportFaults(FaultSet fresh) {
  for (int k = 0; k < kFaultCount; ++k) {
    const Fault f = FaultBit(k);
    if (!(fresh & f)) continue;
    const FaultInfo info = Describe(f);
    const FaultDetail d = safety_.Detail(f);
    // The node raised the heartbeat EMCY itself, with the host's node id.
    if (f != kFaultHeartbeat) {
      node_.RaiseError(info.emcy_code, info.register_bits, d.item,
                       FloatBits(d.value));
    }
  }
  reported_ = static_cast<FaultSet>(reported_ | fresh);
}

void App::ClearReportedFaults(FaultSet cleared) {
  for (int k = 0; k < kFaultCount; ++k) {
    const Fault f = FaultBit(k);
    if (cleared & f) node_.ClearError(Describe(f).emcy_code);
  }
  reported_ = static_cast<FaultSet>(reported_ & ~cleared);
}

void App::WriteStatus() {
  od::Storage& v = values();
  const bool on = drive_.DrivesEnabled() && controller_.configured();
  StatusFlags flags;
  flags.target_reached = on && controller_.target_reached();
  flags.internal_limit = on && controller_.limited();
  flags.warning = param_error_ != ParamError::kOk;
  // Homing mode's meaning of bits 10, 12 and 13 (CiA 402): 10 "target
  // reached" once the homing is over (or not started), 12 attained, 13 an
  // error (refused, not settled, too far).
  const bool homing = on && HomingMode();
  if (homing) {
    const HomingState h = homing_.state();
    flags.target_reached = !homing_.in_progress();
    flags.homing_attained = h == HomingState::kAttained;
    flags.homing_error = h == HomingState::kRefused ||
                         h == HomingState::kNotSettled ||
                         h == HomingState::kTooFar;
  }
  v.statusword = drive_.Statusword(flags);
  // 0x603F, CiA 402's code of the last error: the latched fault's, else
  // that of the heartbeat loss whose 0x6007 reaction the drive is still in
  // (the host reads why a module holds in quick stop), else none.
  const FaultSet latched = drive_.latched();
  v.error_code = latched != 0              ? FirstFaultCode(latched)
                 : drive_.stop_code() != 0 ? drive_.stop_code()
                 : drive_.connection_aborted()
                     ? Describe(kFaultHeartbeat).emcy_code
                     : uint16_t{0};
  v.modes_of_operation_display =
      HomingMode()
          ? kHomingModeOfOperation
          : static_cast<int8_t>(on ? controller_.mode() : RequestedMode());
}

}  // namespace cdra::app
