// Gravity on the coupled arm (--arm): the moment that the weight of every
// link beyond a module, and of the payload at the tool tip, exerts about that
// module's joint centre, at the arm's actual pose.
//
// The statics are the core's (gravity.h, the chain 3.35 of the arm's mounts):
// module k's base frame B_k is the previous platform frame times mount[k],
// its platform frame P_k = B_k Rot(R_k), the tool frame P_wrist tool. With
// c_j the centre of
// mass of link j in {O} and m_j its mass, module k feels
//   M_k = B_k.R^T sum_{j >= k} (c_j - o_k) x m_j g   (+ the payload's term)
// with o_k its joint centre: the statics of the chain beyond the joint, the
// distal links in equilibrium (quasi-static: their inertia is not felt
// upstream, boards/sim/README.md). The masses, centres of mass and gravity
// are the arm's (core::ArmGeometry::link, ::gravity: the arm file's, or a
// truth file's); the payload is a point mass at the tool tip, the origin of
// the tool frame {F}.
#ifndef CDRA_BOARDS_SIM_ARM_GRAVITY_H_
#define CDRA_BOARDS_SIM_ARM_GRAVITY_H_

#include <Eigen/Core>
#include <array>

#include "cdra/core/arm_geometry.h"

namespace cdra::sim {

using ModuleRotations = std::array<Eigen::Matrix3d, core::kModuleCount>;
using ModuleMoments = std::array<Eigen::Vector3d, core::kModuleCount>;

// The gravity moment on each module's platform (N m, in that module's base
// axes, about its joint centre).
ModuleMoments GravityMoments(const core::ArmGeometry<double>& arm_mm,
                             double payload_kg, const ModuleRotations& r);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_ARM_GRAVITY_H_
