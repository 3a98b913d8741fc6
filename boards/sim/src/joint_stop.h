// The joint stops of a module (the plant's mechanical end of travel at the
// arm file's joint limits, core::JointLimits): a stiff spring-damper that
// pushes the platform back when a joint coordinate passes a limit, and never
// pulls (a contact). Stiffness I w^2 and damping 2 I w, critically damped
// against the platform's inertia I about the stop's axis, w = omega_rad_s.
//
// Revolute: on alpha, about y. Spherical (Tilt-&-Torsion, R = Rz(phi)
// Ry(theta) Rz(sigma - phi), §3.3.1): on theta and sigma, each through the
// moment that does work on that coordinate alone. With z the base's z axis,
// z_p the platform's and a = z x z_p / sin(theta) the tilt axis, the angular
// velocity is w = phi' z + theta' a + (sigma' - phi') z_p, so
//   theta' = w . a,              a moment Q a works on theta only;
//   sigma' = w . (z + z_p) / (1 + cos theta), a moment Q (z + z_p) /
//            (1 + cos theta) works on sigma only.
// phi is unbounded in the thesis arm (-pi..pi): it has no stop.
#ifndef CDRA_BOARDS_SIM_JOINT_STOP_H_
#define CDRA_BOARDS_SIM_JOINT_STOP_H_

#include <Eigen/Core>

#include "cdra/core/module.h"

namespace cdra::sim {

struct JointStopParams {
  bool enabled = true;
  // The stop's natural frequency against the platform (rad/s): about 16 mrad
  // of overtravel under the 28 N m that the shoulder feels with 5 kg at the
  // outstretched tool tip; 3 % of the integrator's limit at 100 us.
  double omega_rad_s = 300.0;
};

// The stops' moment (N m, base axes, about the joint centre) at rotation r
// and angular velocity w (rad/s, base axes); zero within the limits.
Eigen::Vector3d JointStopMoment(const core::ModuleGeometry<double>& g,
                                const JointStopParams& p,
                                const Eigen::Vector3d& inertia_kg_m2,
                                const Eigen::Matrix3d& r,
                                const Eigen::Vector3d& w);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_JOINT_STOP_H_
