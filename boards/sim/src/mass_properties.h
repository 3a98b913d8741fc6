// The arm's mass properties as the coupled plant uses them (--arm): the mass
// and centre of mass of each link and the gravity vector. A link is the body
// a module's platform carries: the upper arm (shoulder platform), the forearm
// (elbow platform) and the hand (wrist platform); its centre of mass is given
// in that platform frame, in mm relative to the module's joint centre. The
// gravity vector is in the arm's base frame {O}. The payload is a point mass
// at the tool tip (the origin of the tool frame {F}), set while running.
#ifndef CDRA_BOARDS_SIM_MASS_PROPERTIES_H_
#define CDRA_BOARDS_SIM_MASS_PROPERTIES_H_

#include <Eigen/Core>
#include <array>

#include "cdra/core/arm_geometry.h"

namespace cdra::sim {

struct LinkMass {
  double kg = 0.0;
  Eigen::Vector3d com_mm = Eigen::Vector3d::Zero();
};

struct MassProperties {
  std::array<LinkMass, core::kModuleCount> link;  // core::ModuleIndex
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// The nominal arm's (arm/prototype_arm.yaml, through the generated header).
MassProperties NominalMasses();

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_MASS_PROPERTIES_H_
