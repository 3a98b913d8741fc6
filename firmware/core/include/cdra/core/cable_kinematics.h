// Inverse displacement of a module and its first-order maps: cable vectors
// and lengths (3.12-3.13), the Jacobian J_// (3.20-3.21), its time
// derivative (3.22) and the cable structure matrix A = -J_//^T (4.1-4.2).
#ifndef CDRA_CORE_CABLE_KINEMATICS_H_
#define CDRA_CORE_CABLE_KINEMATICS_H_

#include "cdra/core/module.h"
#include "cdra/core/rotation.h"
#include "cdra/core/types.h"

namespace cdra::core {

// Everything the maps below need about the cables at one platform
// orientation R (base axes): p_i = R p_i^P, the cable vectors L_i = p_i - b_i,
// their lengths l_i and unit vectors l_i / |L_i|.
template <typename T>
struct CableState {
  CablePoints<T> p;  // platform points in base axes, from the joint centre
  CablePoints<T> L;  // cable vectors B_i -> P_i
  CableVector<T> length;
  CablePoints<T> unit;  // unit cable vectors
};

// The platform orientation of a module from its joint coordinates:
// Ry(alpha) (3.11) or the Tilt-&-Torsion R = Rz(phi) Ry(theta) Rz(sigma-phi)
// (3.23).
template <typename T>
inline Mat3<T> ModuleRotation(const ModuleGeometry<T>& g,
                              const JointVector<T>& q) {
  if (g.type == JointType::kRevolute) return Ry<T>(q(0));
  return Rz<T>(q(0)) * Ry<T>(q(1)) * Rz<T>(q(2) - q(0));
}

// Vector closure (3.12) and cable lengths (3.13) at orientation R.
template <typename T>
inline CableState<T> ComputeCables(const ModuleGeometry<T>& g,
                                   const Mat3<T>& R) {
  const int m = g.cables();
  CableState<T> s;
  s.p = R * g.platform;
  s.L = s.p - g.base;
  s.length.resize(m);
  s.unit.resize(3, m);
  for (int i = 0; i < m; ++i) {
    s.length(i) = s.L.col(i).norm();
    s.unit.col(i) = s.L.col(i) / s.length(i);
  }
  return s;
}

// Cable lengths l_i (3.13).
template <typename T>
inline CableVector<T> CableLengths(const ModuleGeometry<T>& g,
                                   const Mat3<T>& R) {
  return ComputeCables(g, R).length;
}

// Keeps the rows of a 3-column quantity that a module's DOF uses: all three
// for a spherical module, only y for the revolute one (omega = (0, w_y, 0),
// §3.2.2).
template <typename T>
inline CableJacobian<T> RestrictToDof(const ModuleGeometry<T>& g,
                                      const CableJacobian<T>& full) {
  if (g.type == JointType::kSpherical) return full;
  return full.col(1);
}

// J_// = J_L^-1 J_X (3.21): row i is (p_i x l_i)^T with l_i the unit vector,
// so that L_dot = J_// omega (3.20). m x n.
template <typename T>
inline CableJacobian<T> Jacobian(const ModuleGeometry<T>& g,
                                 const CableState<T>& s) {
  const int m = g.cables();
  CableJacobian<T> full(m, 3);
  for (int i = 0; i < m; ++i) {
    full.row(i) = s.p.col(i).cross(s.unit.col(i)).transpose();
  }
  return RestrictToDof(g, full);
}

// dJ_//, dt (3.22) for angular velocity omega (base axes; for the revolute
// module only omega_y matters). With p_i x L_i = b_i x p_i the thesis' row is
// -l_dot_i / l_i^2 (b_i x p_i)^T + (b_i x (omega x p_i))^T / l_i.
template <typename T>
inline CableJacobian<T> JacobianRate(const ModuleGeometry<T>& g,
                                     const CableState<T>& s,
                                     const Vec3<T>& omega) {
  const int m = g.cables();
  CableJacobian<T> full(m, 3);
  for (int i = 0; i < m; ++i) {
    const Vec3<T> p = s.p.col(i);
    const Vec3<T> b = g.base.col(i);
    const T l = s.length(i);
    const T l_dot = p.cross(s.unit.col(i)).dot(omega);
    full.row(i) = (-l_dot / (l * l) * b.cross(p) + b.cross(omega.cross(p)) / l)
                      .transpose();
  }
  return RestrictToDof(g, full);
}

// The cable structure matrix A = -J_//^T (4.2): column i is l_i x p_i (4.1).
// n x m.
template <typename T>
inline StructureMatrix<T> Structure(const ModuleGeometry<T>& g,
                                    const CableState<T>& s) {
  return -Jacobian(g, s).transpose();
}

}  // namespace cdra::core

#endif  // CDRA_CORE_CABLE_KINEMATICS_H_
