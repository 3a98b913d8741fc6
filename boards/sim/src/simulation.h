// One module controller in simulation: the real firmware application
// (cdra::app::App, unchanged) on a hal::Board whose devices are a plant
// model (plant_hal.h), stepped in lockstep on the virtual clock: every
// plant step is followed by one pass of the firmware's main loop, whose
// scheduler runs the 1 kHz control and 100 Hz housekeeping tasks when
// their release times come.
#ifndef CDRA_BOARDS_SIM_SIMULATION_H_
#define CDRA_BOARDS_SIM_SIMULATION_H_

#include <cstdint>

#include "cdra/app/app.h"
#include "cdra/core/module.h"
#include "cdra/hal/hal.h"
#include "module_plant.h"
#include "plant_hal.h"

namespace cdra::sim {

class Simulation {
 public:
  // The port, storage and e-stop must outlive the simulation.
  Simulation(const core::ModuleGeometry<double>& truth_mm,
             const PlantParams& plant, uint8_t node_id, hal::CanPort& can,
             hal::Storage& storage, const hal::EStop& estop);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Power-on: the firmware loads its parameters and sends its boot-up.
  void Start() { app_.Start(); }

  // Runs plant and firmware until virtual time `t_us` (whole plant steps:
  // stops at the last step boundary not after it).
  void AdvanceTo(uint64_t t_us);

  // One plant step, then one pass of the firmware's main loop (unless
  // stalled): the lockstep of the coupled arm (arm_simulation.h).
  void Step();

  // One pass of the firmware's main loop at the current virtual time, so
  // that frames just received are handled without waiting for a plant step.
  void PollFirmware() {
    if (!Stalled()) app_.Step();
  }

  // A test of the loop-overrun fault (--stall-at): from virtual time
  // `at_us` the firmware's main loop does not run for `for_us`, as if one
  // control step had taken that long, while the plant goes on with the
  // motor torques last written.
  void StallAt(uint64_t at_us, uint64_t for_us) {
    stall_from_us_ = at_us;
    stall_until_us_ = at_us + for_us;
  }

  // A test of the lost-cable behaviour (--cut-cable): cable `cable` (0..)
  // is cut at virtual time `at_us`.
  void CutAt(uint64_t at_us, int cable) {
    cut_at_us_ = at_us;
    cut_cable_ = cable;
  }
  // A test of the collision check (--bump-at): an external moment `nm` (N m)
  // on the platform from `at_us` for `for_us`.
  void BumpAt(uint64_t at_us, uint64_t for_us, const Eigen::Vector3d& nm) {
    bump_from_us_ = at_us;
    bump_until_us_ = at_us + for_us;
    bump_nm_ = nm;
  }

  uint64_t now_us() const { return plant_.time_us(); }
  bool Stalled() const {
    return now_us() >= stall_from_us_ && now_us() < stall_until_us_;
  }
  const ModulePlant& plant() const { return plant_; }
  ModulePlant& plant() { return plant_; }
  const app::App& app() const { return app_; }

 private:
  ModulePlant plant_;
  PlantEncoders encoders_;
  PlantMotors motors_;
  PlantTensionSensors sensors_;
  PlantClock clock_;
  app::App app_;
  uint64_t stall_from_us_ = 0;
  uint64_t stall_until_us_ = 0;  // no stall while equal to stall_from_us_
  // The cut and the bump at the plant's time (before each plant step).
  void ApplyEvents();
  int cut_cable_ = -1;  // none
  uint64_t cut_at_us_ = 0;
  uint64_t bump_from_us_ = 0;
  uint64_t bump_until_us_ = 0;  // no bump while equal to bump_from_us_
  Eigen::Vector3d bump_nm_ = Eigen::Vector3d::Zero();
  bool bumping_ = false;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_SIMULATION_H_
