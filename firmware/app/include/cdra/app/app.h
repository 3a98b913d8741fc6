// The module-controller application: one image for the shoulder, elbow and
// wrist controllers (issue 3, part 2). It owns the CANopen node and its
// object dictionary, the parameter store, the CiA 402 state machine, the
// scheduler and the module's control, and runs them against a hal::Board.
//
// What a board does:
//   static cdra::app::App app(board, {node_id});  // one, long-lived
//   app.Start();                                  // once, after power-on
//   for (;;) app.Step();                          // as often as possible
// Step polls the CAN port (NMT, SDO, PDO, heartbeat, EMCY) and runs the
// fixed-rate tasks that are due: the control task (1 kHz: sensing, fault
// checks, state machine, loops, motor torques, telemetry) and the
// housekeeping task (100 Hz: forward kinematics, pose telemetry). On the
// sim the same calls run on the virtual clock.
//
// The role comes from parameters: the geometry objects of the dictionary
// (saved with 0x1010); while they are unconfigured (joint type 0) the
// factory geometry of the embedded default arm for the node id is used
// (1 shoulder, 2 elbow, 3 wrist). The home pose (§5.2.5a) is the stored
// one (0x2090, 0x2091 = 1: the encoders are absolute) once the module has
// been homed (0x6060 = 6, homing.h); until then the encoders' counts at
// power-on.
#ifndef CDRA_APP_APP_H_
#define CDRA_APP_APP_H_

#include <cstdint>

#include "cdra/app/collision.h"
#include "cdra/app/drive_state_machine.h"
#include "cdra/app/homing.h"
#include "cdra/app/known_moment.h"
#include "cdra/app/lost_cable.h"
#include "cdra/app/module_controller.h"
#include "cdra/app/od_binding.h"
#include "cdra/app/safety_monitor.h"
#include "cdra/app/scheduler.h"
#include "cdra/app/storage_persistence.h"
#include "cdra/canopen/node.h"
#include "cdra/canopen/node_listener.h"
#include "cdra/hal/hal.h"

namespace cdra::app {

struct AppConfig {
  uint8_t node_id = 1;                      // 1..127, from the board
  uint32_t control_period_us = 1000;        // the loops' rate
  uint32_t housekeeping_period_us = 10000;  // FK and pose telemetry
  float max_joint_rate_rad_s = 1.0f;        // setpoint rate limit (mode -1)
};

class App : public canopen::NodeListener {
 public:
  App(const hal::Board& board, const AppConfig& config);
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // Power-on: loads the saved parameters (or the defaults), sends the
  // CANopen boot-up, leaves "not ready to switch on" and starts the tasks.
  void Start();
  // One pass of the main loop.
  void Step();

  const DriveStateMachine& drive() const { return drive_; }
  const ModuleController& controller() const { return controller_; }
  const Homing& homing() const { return homing_; }
  const CollisionMonitor& collision() const { return collision_; }
  const Scheduler& scheduler() const { return scheduler_; }
  canopen::Node& node() { return node_; }
  od::Storage& values() { return dictionary_.values(); }
  // Why the current parameters cannot run the module (kOk if they can).
  ParamError parameter_error() const { return param_error_; }
  // Control steps in which the drives were powered.
  uint32_t driven_steps() const { return driven_steps_; }

  // canopen::NodeListener
  void OnReset(canopen::ResetKind kind) override;
  void OnSync(uint8_t counter) override;
  void OnRpdoWritten(size_t pdo) override;
  void OnHeartbeatLost(uint8_t node_id) override;
  void OnHeartbeatResumed(uint8_t node_id) override;
  canopen::SdoAbort OnSdoWrite(const canopen::OdEntry& entry,
                               const uint8_t* data, size_t size) override;
  void OnObjectWritten(const canopen::OdEntry& entry) override;

 private:
  class PeriodicTask : public Task {
   public:
    using Body = void (App::*)(uint64_t now_us, uint32_t period_us);
    PeriodicTask(App& app, Body body) : app_(app), body_(body) {}
    void Run(uint64_t now_us, uint32_t period_us) override {
      (app_.*body_)(now_us, period_us);
    }

   private:
    App& app_;
    Body body_;
  };

  // RPDO4 (0-based 3): the joint velocity setpoints.
  static constexpr size_t kJointRatePdo = 3;
  void WriteLoopPeriods();
  void ControlStep(uint64_t now_us, uint32_t period_us);
  void Housekeeping(uint64_t now_us, uint32_t period_us);

  // Re-reads the configuration objects into the controller.
  void Reconfigure();
  // The peer RPDOs (their COB-IDs from the roster if not configured) and
  // the known moment's slots and timeout (known_moment.h).
  void ConfigurePeers();
  // At SYNC: the known moment into the law and 0x2206/0x2207.
  void UpdateKnownMoment();
  void ApplyControlword();
  void ApplyJointSetpoint();
  void ApplyLengthSetpoint();
  void ApplyTensionSetpoint();
  void ApplyInterpolationPeriod();
  Mode RequestedMode() const;
  // 0x6060 = 6: the controller pulls with the home tensions (mode -3's
  // loops) and a homing can be started.
  bool HomingMode() const;
  // Controlword bit 4's edges in homing mode.
  void ApplyHomingStart(uint16_t controlword);
  // One homing step; sets the home when it is attained.
  void StepHoming(float dt);
  // 0x2092 from the homing.
  void WriteHome();

  // Power the drives or not, as the state machine says.
  void Actuate(float dt);
  // Starts the controller for a new entry into Operation enabled.
  void Engage();
  // The e-stop input (docs/safety.md): a quick stop with the cables held,
  // EMCY 0xFF06 while pressed, no enable until released.
  void ApplyEStop(bool pressed);
  // Cables newly judged lost: degraded mode on the rest if they hold the
  // module, else a quick stop (lost_cable.h).
  void LoseCables(core::CableMask fresh);
  // The collision check of one control step (collision.h).
  void CheckCollision(bool armed, float dt);
  void ReportFaults(FaultSet fresh);
  void ClearReportedFaults(FaultSet cleared);
  void WriteStatus();

  hal::Board board_;
  AppConfig config_;
  od::Dictionary dictionary_;
  StoragePersistence persistence_;
  canopen::Node node_;
  DriveStateMachine drive_;
  Scheduler scheduler_;
  PeriodicTask control_task_;
  PeriodicTask housekeeping_task_;
  ModuleController controller_;
  Homing homing_;
  KnownMoment known_moment_;
  bool homing_start_bit_ = false;  // controlword bit 4 as last written
  bool homing_gains_ = false;      // the controller runs with 0x2093
  SafetyMonitor safety_;
  LostCableDetector lost_detector_;
  bool lost_holding_ = true;  // the remaining cables hold (lost_cable.h)
  CollisionMonitor collision_;
  bool estop_ = false;  // the e-stop input as last seen
  ParamError param_error_ = ParamError::kModule;
  bool heartbeat_fault_ = false;    // lost, with 0x6007 = 1 (a fault)
  bool joint_rates_fresh_ = false;  // 0x2120 written since the last setpoint
  bool started_ = false;
  int control_task_id_ = 0;
  uint32_t control_overruns_ = 0;  // the control task's overruns seen so far
  uint64_t last_control_us_ = 0;
  uint32_t engaged_count_ = 0;  // drive_.enable_count() at the last Engage
  FaultSet reported_ = 0;       // faults whose EMCY is active
  uint32_t driven_steps_ = 0;
};

}  // namespace cdra::app

#endif  // CDRA_APP_APP_H_
