#include "arm_simulation.h"

namespace cdra::sim {

ArmSimulation::ArmSimulation(
    const core::ArmGeometry<double>& arm_mm,
    const std::array<ArmModuleSetup, core::kModuleCount>& modules,
    const hal::EStop& estop) {
  std::array<ModulePlant*, core::kModuleCount> plants;
  for (int k = 0; k < core::kModuleCount; ++k) {
    const ArmModuleSetup& m = modules[k];
    modules_[k] = std::make_unique<Simulation>(m.truth_mm, m.plant, m.node_id,
                                               *m.can, *m.storage, estop);
    plants[k] = &modules_[k]->plant();
  }
  plant_ = std::make_unique<ArmPlant>(arm_mm, plants);
  plant_->ApplyGravity();
}

void ArmSimulation::Start() {
  for (auto& m : modules_) m->Start();
}

void ArmSimulation::Step() {
  plant_->ApplyGravity();
  for (auto& m : modules_) m->Step();
}

void ArmSimulation::AdvanceTo(uint64_t t_us) {
  const uint32_t step = modules_[0]->plant().step_us();
  while (now_us() + step <= t_us) Step();
}

void ArmSimulation::PollFirmware() {
  for (auto& m : modules_) m->PollFirmware();
}

}  // namespace cdra::sim
