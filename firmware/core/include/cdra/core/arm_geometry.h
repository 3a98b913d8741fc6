// Geometry of the 7-DOF arm (§3.4): shoulder (3-DOF), elbow (1-DOF) and
// wrist (3-DOF) modules in series, joined by fixed rigid transforms.
//
// Frames (docs/conventions.md): each module has a base frame at its joint
// centre, fixed to the previous body, and a platform frame, also at the
// joint centre, turned by the module's rotation R. The chain (3.35) is
//   T_OF = M_S Rot(R_OS) M_E Rot(R_SE) M_W Rot(R_EW) M_F
// with the fixed mounts M_S = T(p_os), M_E = T(p_se), M_W = T(p_ew) and the
// tool M_F = T(p_wf) for the thesis prototype. Mounts may also rotate.
#ifndef CDRA_CORE_ARM_GEOMETRY_H_
#define CDRA_CORE_ARM_GEOMETRY_H_

#include "cdra/core/module.h"
#include "cdra/core/types.h"

namespace cdra::core {

// An element of SE(3) as the ordered pair (p, R) of (3.1).
template <typename T>
struct RigidTransform {
  Mat3<T> R = Mat3<T>::Identity();
  Vec3<T> p = Vec3<T>::Zero();

  RigidTransform operator*(const RigidTransform& o) const {
    return {R * o.R, p + R * o.p};
  }
  Vec3<T> operator*(const Vec3<T>& x) const { return p + R * x; }
  RigidTransform Inverse() const {
    return {R.transpose(), -(R.transpose() * p)};
  }
  Mat4<T> Matrix() const {
    Mat4<T> m = Mat4<T>::Identity();
    m.template topLeftCorner<3, 3>() = R;
    m.template topRightCorner<3, 1>() = p;
    return m;
  }
  static RigidTransform Rotation(const Mat3<T>& r) {
    return {r, Vec3<T>::Zero()};
  }

  template <typename U>
  RigidTransform<U> Cast() const {
    return {R.template cast<U>(), p.template cast<U>()};
  }
};

enum ModuleIndex { kShoulder = 0, kElbow = 1, kWrist = 2, kModuleCount = 3 };

// The rigid link a module's platform carries (the shoulder's: the upper arm
// with the elbow's base; the elbow's: the forearm with the wrist's base; the
// wrist's: the hand and tool flange), as one point mass (docs/arm-file.md).
template <typename T>
struct LinkMass {
  T kg = T(0);                    // mass
  Vec3<T> com = Vec3<T>::Zero();  // centre of mass, mm, platform frame

  template <typename U>
  LinkMass<U> Cast() const {
    return {U(kg), com.template cast<U>()};
  }
};

template <typename T>
struct ArmGeometry {
  // shoulder, elbow, wrist
  ModuleGeometry<T> module[kModuleCount];
  // mount[i]: previous body frame -> base frame of module i
  // ({O} -> S, shoulder platform -> E, elbow platform -> W).
  RigidTransform<T> mount[kModuleCount];
  // wrist platform frame -> tool frame {F}.
  RigidTransform<T> tool;
  // link[i]: the link module i's platform carries.
  LinkMass<T> link[kModuleCount];
  // Gravitational acceleration in {O}, m/s^2 (so that kg x m/s^2 x mm is a
  // moment in N mm); the arm file declares it (zero for an arm built here).
  Vec3<T> gravity = Vec3<T>::Zero();

  template <typename U>
  ArmGeometry<U> Cast() const {
    ArmGeometry<U> a;
    for (int i = 0; i < kModuleCount; ++i) {
      a.module[i] = module[i].template Cast<U>();
      a.mount[i] = mount[i].template Cast<U>();
      a.link[i] = link[i].template Cast<U>();
    }
    a.tool = tool.template Cast<U>();
    a.gravity = gravity.template cast<U>();
    return a;
  }
};

// The forward chain (3.35): tool pose T_OF from the three module rotations
// (R_OS, R_SE, R_EW), each in its module's base frame.
template <typename T>
inline RigidTransform<T> ToolPose(const ArmGeometry<T>& arm, const Mat3<T>& r_s,
                                  const Mat3<T>& r_e, const Mat3<T>& r_w) {
  using X = RigidTransform<T>;
  return arm.mount[kShoulder] * X::Rotation(r_s) * arm.mount[kElbow] *
         X::Rotation(r_e) * arm.mount[kWrist] * X::Rotation(r_w) * arm.tool;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_ARM_GEOMETRY_H_
