#include "arm_gravity.h"

#include "cdra/core/gravity.h"

namespace cdra::sim {

ModuleMoments GravityMoments(const core::ArmGeometry<double>& arm_mm,
                             double payload_kg, const ModuleRotations& r) {
  constexpr double kMetresPerMm = 1e-3;
  Eigen::Matrix3d rotation[core::kModuleCount];
  for (int k = 0; k < core::kModuleCount; ++k) rotation[k] = r[k];
  // The core's statics (gravity.h): what the cables must exert, all three
  // components; gravity's moment on the platform is minus that.
  Eigen::Vector3d hold[core::kModuleCount];
  core::HoldingMoments(arm_mm, core::LocateMasses(arm_mm, rotation), payload_kg,
                       hold);
  ModuleMoments out;
  for (int k = 0; k < core::kModuleCount; ++k) {
    out[k] = -kMetresPerMm * hold[k];
  }
  return out;
}

}  // namespace cdra::sim
