#include "arm_plant.h"

namespace cdra::sim {

ArmPlant::ArmPlant(const core::ArmGeometry<double>& arm_mm,
                   const std::array<ModulePlant*, core::kModuleCount>& plants)
    : arm_mm_(arm_mm), plants_(plants) {}

ModuleRotations ArmPlant::rotations() const {
  ModuleRotations r;
  for (int k = 0; k < core::kModuleCount; ++k) r[k] = plants_[k]->rotation();
  return r;
}

void ArmPlant::ApplyGravity() {
  const ModuleMoments m = GravityMoments(arm_mm_, payload_kg_, rotations());
  for (int k = 0; k < core::kModuleCount; ++k) {
    plants_[k]->SetGravityMoment(m[k]);
  }
}

core::RigidTransform<double> ArmPlant::ToolPose() const {
  const ModuleRotations r = rotations();
  return core::ToolPose(arm_mm_, r[core::kShoulder], r[core::kElbow],
                        r[core::kWrist]);
}

}  // namespace cdra::sim
