// The known external moment on each module of the arm: the gravity of every
// link distal to its joint and of a payload at the tool point, for the arm's
// seven joint coordinates (docs/control.md, "Gravity and payload").
//
// A module's platform is in equilibrium when its cables balance the external
// moment about its joint centre, A t = D (4.1), with D the moment the cables
// must exert (a_i = l_i x p_i is cable i's moment per newton, so A t is the
// cables' moment on the platform). Gravity's moment about joint k is
//   M_k = sum_{j >= k} (x_j - c_k) x (m_j g) + (x_F - c_k) x (m_p g),
// with c_k the joint centre, x_j link j's centre of mass (link j: the one
// module j's platform carries), x_F the tool point, m_p the payload, all
// in {O} from the chain (3.35); so D_k = -M_k, expressed in module k's base
// frame. The revolute elbow's joint takes every moment but the one about its
// y axis (§4.3.1): its D is M_y alone, as in (4.1).
//
// Units: kg, m/s^2 and mm, so that D is in N mm like the rest of the statics.
#ifndef CDRA_CORE_GRAVITY_H_
#define CDRA_CORE_GRAVITY_H_

#include "cdra/core/arm_geometry.h"
#include "cdra/core/arm_ik.h"
#include "cdra/core/arm_velocity.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/null_space.h"
#include "cdra/core/types.h"

namespace cdra::core {

// One module's joint coordinates out of the arm's seven: (phi, theta, sigma)
// for the shoulder and the wrist, (alpha) for the elbow.
template <typename T>
inline JointVector<T> ModuleJointVector(const ArmJoints<T>& q, int module) {
  JointVector<T> v(module == kElbow ? 1 : 3);
  if (module == kElbow) {
    v(0) = q.elbow;
  } else {
    const Vec3<T>& s = module == kShoulder ? q.shoulder : q.wrist;
    v << s(0), s(1), s(2);
  }
  return v;
}

// Where the masses are, in {O}: each module's joint centre, each link's
// centre of mass, the tool point, and each module's base orientation.
template <typename T>
struct MassPoints {
  Vec3<T> joint[kModuleCount];
  Vec3<T> link[kModuleCount];
  Vec3<T> tool;
  Mat3<T> base[kModuleCount];
};

// The chain (3.35) at the modules' platform orientations R_k (base frame ->
// platform frame).
template <typename T>
inline MassPoints<T> LocateMasses(const ArmGeometry<T>& arm,
                                  const Mat3<T> (&rotation)[kModuleCount]) {
  using X = RigidTransform<T>;
  RigidTransform<T> frame[kModuleCount];
  internal::ModuleBaseFrames(arm, rotation, frame);
  MassPoints<T> out;
  for (int k = 0; k < kModuleCount; ++k) {
    const X platform = frame[k] * X::Rotation(rotation[k]);
    out.joint[k] = frame[k].p;
    out.link[k] = platform * arm.link[k].com;
    out.base[k] = frame[k].R;
    if (k == kWrist) out.tool = platform * arm.tool.p;
  }
  return out;
}

// The same at the joint coordinates q.
template <typename T>
inline MassPoints<T> LocateMasses(const ArmGeometry<T>& arm,
                                  const ArmJoints<T>& q) {
  Mat3<T> rotation[kModuleCount];
  for (int k = 0; k < kModuleCount; ++k) {
    rotation[k] = ModuleRotation(arm.module[k], ModuleJointVector(q, k));
  }
  return LocateMasses(arm, rotation);
}

// The potential energy of the arm and the payload, N mm, zero at the origin
// of {O}: V = -sum_j m_j g . x_j - m_p g . x_F. Its gradient over the joint
// coordinates is what the cables' moments must balance (virtual work).
template <typename T>
inline T PotentialEnergy(const ArmGeometry<T>& arm, const ArmJoints<T>& q,
                         const T& payload_kg) {
  const MassPoints<T> x = LocateMasses(arm, q);
  T v = -payload_kg * arm.gravity.dot(x.tool);
  for (int k = 0; k < kModuleCount; ++k) {
    v -= arm.link[k].kg * arm.gravity.dot(x.link[k]);
  }
  return v;
}

// D_known of every module (n x 1 each, N mm, its base frame): the moment its
// cables must exert to hold the distal links and the payload (see the top).
template <typename T>
struct GravityMoments {
  WrenchVector<T> d[kModuleCount];
};

// The moment every module's cables must exert about its joint centre to hold
// the distal links and the payload, all three components (N mm, its base
// frame): D_known before the joint takes what its cables cannot exert (the
// elbow's bearing). Minus it is the moment of gravity on the platform.
template <typename T>
inline void HoldingMoments(const ArmGeometry<T>& arm, const MassPoints<T>& x,
                           const T& payload_kg, Vec3<T> (&d)[kModuleCount]) {
  // Accumulated from the tool inwards: the force and first moment (about
  // {O}) of everything distal to joint k, so that the moment about c_k is
  // first_moment - c_k x force.
  Vec3<T> force = payload_kg * arm.gravity;
  Vec3<T> first_moment = x.tool.cross(force);
  for (int k = kModuleCount - 1; k >= 0; --k) {
    const Vec3<T> f = arm.link[k].kg * arm.gravity;
    force += f;
    first_moment += x.link[k].cross(f);
    const Vec3<T> about_joint = first_moment - x.joint[k].cross(force);
    d[k] = -(x.base[k].transpose() * about_joint);
  }
}

template <typename T>
inline GravityMoments<T> KnownMoments(const ArmGeometry<T>& arm,
                                      const ArmJoints<T>& q,
                                      const T& payload_kg) {
  Vec3<T> d[kModuleCount];
  HoldingMoments(arm, LocateMasses(arm, q), payload_kg, d);
  GravityMoments<T> out;
  for (int k = 0; k < kModuleCount; ++k) {
    out.d[k] = internal::DofPart(arm.module[k], d[k]);
  }
  return out;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_GRAVITY_H_
