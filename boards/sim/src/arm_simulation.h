// The coupled arm in one process (cdra-sim --arm): the three module
// controllers, each the real firmware (a Simulation) on its own bus port and
// storage, so that on the bus they are three nodes as on the real arm, and
// their plants joined by gravity (ArmPlant). Stepped in lockstep on one
// virtual clock: before every plant step the gravity of the arm's pose is
// applied to the three platforms, then each plant steps and its firmware
// runs one pass of its main loop.
#ifndef CDRA_BOARDS_SIM_ARM_SIMULATION_H_
#define CDRA_BOARDS_SIM_ARM_SIMULATION_H_

#include <array>
#include <cstdint>
#include <memory>

#include "arm_plant.h"
#include "cdra/core/arm_geometry.h"
#include "cdra/hal/hal.h"
#include "simulation.h"

namespace cdra::sim {

// One module of the arm: its true geometry, plant parameters, node id and
// the devices its firmware talks to (outliving the simulation).
struct ArmModuleSetup {
  core::ModuleGeometry<double> truth_mm;
  PlantParams plant;
  uint8_t node_id = 0;
  hal::CanPort* can = nullptr;
  hal::Storage* storage = nullptr;
};

class ArmSimulation {
 public:
  // `arm_mm`: the chain's mounts and tool, the links' masses, the gravity.
  ArmSimulation(const core::ArmGeometry<double>& arm_mm,
                const std::array<ArmModuleSetup, core::kModuleCount>& modules,
                const hal::EStop& estop);

  void Start();
  // Runs the arm until virtual time `t_us` (whole plant steps).
  void AdvanceTo(uint64_t t_us);
  // One lockstep step: gravity, then each module's plant and firmware.
  void Step();
  void PollFirmware();

  uint64_t now_us() const { return modules_[0]->now_us(); }
  Simulation& module(int k) { return *modules_[k]; }
  const Simulation& module(int k) const { return *modules_[k]; }
  ArmPlant& plant() { return *plant_; }
  const ArmPlant& plant() const { return *plant_; }

 private:
  std::array<std::unique_ptr<Simulation>, core::kModuleCount> modules_;
  std::unique_ptr<ArmPlant> plant_;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_ARM_SIMULATION_H_
