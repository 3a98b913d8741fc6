#include "simulation.h"

namespace cdra::sim {

Simulation::Simulation(const core::ModuleGeometry<double>& truth_mm,
                       const PlantParams& plant, uint8_t node_id,
                       hal::CanPort& can, hal::Storage& storage,
                       const hal::EStop& estop)
    : plant_(truth_mm, plant),
      encoders_(plant_),
      motors_(plant_),
      sensors_(plant_),
      clock_(plant_),
      app_(
          hal::Board{can, clock_, encoders_, motors_, sensors_, storage, estop},
          app::AppConfig{node_id}) {}

void Simulation::AdvanceTo(uint64_t t_us) {
  while (plant_.time_us() + plant_.step_us() <= t_us) Step();
}

void Simulation::Step() {
  plant_.Step();
  if (!Stalled()) app_.Step();
}

}  // namespace cdra::sim
