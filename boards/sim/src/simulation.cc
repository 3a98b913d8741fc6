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
  ApplyEvents();
  plant_.Step();
  if (!Stalled()) app_.Step();
}

void Simulation::ApplyEvents() {
  const uint64_t now = plant_.time_us();
  if (cut_cable_ >= 0 && now >= cut_at_us_ && !plant_.cut(cut_cable_)) {
    plant_.CutCable(cut_cable_);
  }
  // Only at the bump's edges: the moment is the plant's to keep otherwise.
  const bool bump = now >= bump_from_us_ && now < bump_until_us_;
  if (bump != bumping_) {
    plant_.set_external_moment(bump ? bump_nm_ : Eigen::Vector3d::Zero());
    bumping_ = bump;
  }
}

}  // namespace cdra::sim
