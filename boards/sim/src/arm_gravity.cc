#include "arm_gravity.h"

namespace cdra::sim {

ArmFrames ComputeArmFrames(const core::ArmGeometry<double>& arm_mm,
                           const ModuleRotations& r) {
  using X = core::RigidTransform<double>;
  ArmFrames f;
  X previous;  // {O}
  for (int k = 0; k < core::kModuleCount; ++k) {
    f.base[k] = previous * arm_mm.mount[k];
    f.platform[k] = f.base[k] * X::Rotation(r[k]);
    previous = f.platform[k];
  }
  f.tool = previous * arm_mm.tool;
  return f;
}

ModuleMoments GravityMoments(const core::ArmGeometry<double>& arm_mm,
                             double payload_kg, const ModuleRotations& r) {
  constexpr double kMetresPerMm = 1e-3;
  const ArmFrames f = ComputeArmFrames(arm_mm, r);
  const Eigen::Vector3d& g = arm_mm.gravity;
  // Weights (N) and where they act (mm, {O}): the links, then the payload.
  std::array<Eigen::Vector3d, core::kModuleCount + 1> at, weight;
  for (int j = 0; j < core::kModuleCount; ++j) {
    at[j] = f.platform[j] * arm_mm.link[j].com;
    weight[j] = arm_mm.link[j].kg * g;
  }
  at[core::kModuleCount] = f.tool.p;
  weight[core::kModuleCount] = payload_kg * g;
  ModuleMoments out;
  for (int k = 0; k < core::kModuleCount; ++k) {
    const Eigen::Vector3d& centre = f.base[k].p;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int j = k; j <= core::kModuleCount; ++j) {
      m += (at[j] - centre).cross(weight[j]);
    }
    out[k] = f.base[k].R.transpose() * (kMetresPerMm * m);
  }
  return out;
}

}  // namespace cdra::sim
