// The velocity and acceleration maps of a module in its joint coordinates
// (§3.2.2-3.3.3): the spooling rates and accelerations a joint-space motion
// (q, q_dot, q_ddot) gives the cables,
//   L_dot  = J_// omega                            (3.21)
//   L_ddot = J_// omega_dot + J_//_dot omega       (3.22)
// with omega and omega_dot from the joint rates: for the revolute module
// omega = (0, alpha_dot, 0) (§3.2.2), for the spherical one the
// Tilt-and-Torsion maps omega = E_T&T q_dot (3.31) and
// omega_dot = (E_phi phi_dot + E_theta theta_dot) q_dot + E_T&T q_ddot
// (3.33). What the setpoint generator feeds forward to the cable loops
// (setpoint.h), exact where a finite difference of the reference lags and
// amplifies its rounding.
#ifndef CDRA_CORE_JOINT_RATES_H_
#define CDRA_CORE_JOINT_RATES_H_

#include "cdra/core/arm_velocity.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/tilt_torsion.h"
#include "cdra/core/types.h"

namespace cdra::core {

namespace internal {

template <typename T>
inline Vec3<T> JointTriple(const JointVector<T>& x) {
  return Vec3<T>(x(0), x(1), x(2));
}

}  // namespace internal

// The platform's angular velocity (base frame) for joint rates q_dot at q:
// (0, alpha_dot, 0) or E_T&T q_dot (3.31).
template <typename T>
inline Vec3<T> JointAngularVelocity(const ModuleGeometry<T>& g,
                                    const JointVector<T>& q,
                                    const JointVector<T>& q_dot) {
  if (g.type != JointType::kSpherical) return Vec3<T>(T(0), q_dot(0), T(0));
  return TiltTorsionE(internal::JointTriple(q)) * internal::JointTriple(q_dot);
}

// The platform's angular acceleration: (0, alpha_ddot, 0) or (3.33).
template <typename T>
inline Vec3<T> JointAngularAcceleration(const ModuleGeometry<T>& g,
                                        const JointVector<T>& q,
                                        const JointVector<T>& q_dot,
                                        const JointVector<T>& q_ddot) {
  if (g.type != JointType::kSpherical) return Vec3<T>(T(0), q_ddot(0), T(0));
  return TiltTorsionAngularAcceleration(internal::JointTriple(q),
                                        internal::JointTriple(q_dot),
                                        internal::JointTriple(q_ddot));
}

// L_dot for joint rates q_dot at q; `s` the cables at q
// (ComputeCables(g, ModuleRotation(g, q))).
template <typename T>
inline CableVector<T> JointCableRates(const ModuleGeometry<T>& g,
                                      const CableState<T>& s,
                                      const JointVector<T>& q,
                                      const JointVector<T>& q_dot) {
  return CableRates(g, s, JointAngularVelocity(g, q, q_dot));
}

// L_ddot for the joint motion (q, q_dot, q_ddot) (3.22 with 3.31, 3.33).
template <typename T>
inline CableVector<T> JointCableAccelerations(const ModuleGeometry<T>& g,
                                              const CableState<T>& s,
                                              const JointVector<T>& q,
                                              const JointVector<T>& q_dot,
                                              const JointVector<T>& q_ddot) {
  return CableAccelerations(g, s, JointAngularVelocity(g, q, q_dot),
                            JointAngularAcceleration(g, q, q_dot, q_ddot));
}

}  // namespace cdra::core

#endif  // CDRA_CORE_JOINT_RATES_H_
