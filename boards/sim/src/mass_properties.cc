#include "mass_properties.h"

namespace cdra::sim {

// PENDING the arm file's mass properties (issue 8 item 3): plausible values
// for the ~1 kg prototype of §5.2.5 until the generated header carries them.
MassProperties NominalMasses() {
  MassProperties m;
  m.link[core::kShoulder] = {0.45, Eigen::Vector3d(0.0, 0.0, 150.0)};
  m.link[core::kElbow] = {0.35, Eigen::Vector3d(0.0, 0.0, 100.0)};
  m.link[core::kWrist] = {0.20, Eigen::Vector3d(0.0, 0.0, 40.0)};
  return m;
}

}  // namespace cdra::sim
