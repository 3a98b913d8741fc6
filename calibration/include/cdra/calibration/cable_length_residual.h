// The measurement model of module self-calibration (thesis §6.3, our
// default method: docs/calibration.md): the length a module controller
// reports for cable i at pose k,
//
//   l_ik = c_i + g_i * |R_k p_i - b_i|                                  (1)
//
// with |R_k p_i - b_i| the attachment-to-attachment distance of the core
// (3.12-3.13, cable_kinematics.h), b_i the base point, p_i the platform
// point, R_k the platform's orientation, c_i the cable's length offset (the
// encoders count changes from the home, so absolute lengths are unknown
// while the geometry is) and g_i its drum scale (true over nominal drum
// radius; 1 unless estimated). These are Ceres cost functors, templated so
// that ceres::Jet differentiates the core itself.
#ifndef CDRA_CALIBRATION_CABLE_LENGTH_RESIDUAL_H_
#define CDRA_CALIBRATION_CABLE_LENGTH_RESIDUAL_H_

#include <ceres/rotation.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/types.h"

namespace cdra::calibration {

// The rotation of a unit quaternion (w, x, y, z), the storage of
// ceres::QuaternionManifold.
template <typename T>
inline core::Mat3<T> QuaternionRotation(const T* q) {
  T r[9];
  ceres::QuaternionToRotation(q, r);  // row-major
  core::Mat3<T> m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return m;
}

// |R p - b| for one cable, through the core's ComputeCables (3.12-3.13).
template <typename T>
inline T AttachmentDistance(const T* b, const T* p, const core::Mat3<T>& R) {
  core::ModuleGeometry<T> g;
  g.base.resize(3, 1);
  g.platform.resize(3, 1);
  g.base.col(0) = Eigen::Map<const core::Vec3<T>>(b);
  g.platform.col(0) = Eigen::Map<const core::Vec3<T>>(p);
  return core::CableLengths(g, R)(0);
}

// (1) at a pose of a spherical module, its orientation a unit quaternion.
// Parameter blocks: orientation (4), base point (3), platform point (3),
// offset (1), drum scale (1). Residual in mm.
struct SphericalCableLength {
  double measured_mm;

  template <typename T>
  bool operator()(const T* q, const T* b, const T* p, const T* offset,
                  const T* scale, T* residual) const {
    residual[0] = offset[0] +
                  scale[0] * AttachmentDistance(b, p, QuaternionRotation(q)) -
                  T(measured_mm);
    return true;
  }
};

// (1) at a pose of the revolute module, its orientation the angle alpha
// about y (3.11, ModuleRotation). Blocks: alpha (1), base point (3),
// platform point (3), offset (1), drum scale (1).
struct RevoluteCableLength {
  double measured_mm;

  template <typename T>
  bool operator()(const T* alpha, const T* b, const T* p, const T* offset,
                  const T* scale, T* residual) const {
    core::ModuleGeometry<T> g;
    g.type = core::JointType::kRevolute;
    core::JointVector<T> q(1);
    q(0) = alpha[0];
    const core::Mat3<T> R = core::ModuleRotation(g, q);
    residual[0] =
        offset[0] + scale[0] * AttachmentDistance(b, p, R) - T(measured_mm);
    return true;
  }
};

// A distance between two platform points measured on the real part
// (§6.3.2, p_ik), as a prior: (|p_i - p_k| - d) / sigma. Blocks: p_i, p_k.
struct PlatformDistancePrior {
  double distance_mm;
  double sigma_mm;

  template <typename T>
  bool operator()(const T* pi, const T* pk, T* residual) const {
    const core::Vec3<T> d = Eigen::Map<const core::Vec3<T>>(pi) -
                            Eigen::Map<const core::Vec3<T>>(pk);
    residual[0] = (d.norm() - T(distance_mm)) / T(sigma_mm);
    return true;
  }
};

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_CABLE_LENGTH_RESIDUAL_H_
