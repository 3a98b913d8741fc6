// Conversions between the numpy-facing Eigen types nanobind hands us
// (dynamic size, heap) and the core's fixed-capacity types, with the size
// checks the core itself leaves to its callers. Violations raise
// ValueError in Python.
#ifndef CDRA_HOST_SRC_CONVERT_H_
#define CDRA_HOST_SRC_CONVERT_H_

#include <nanobind/nanobind.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/module.h"
#include "cdra/core/types.h"

namespace cdra::host {

namespace nb = nanobind;

using core::kMaxCables;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using ModuleGeometryD = core::ModuleGeometry<double>;
using ArmGeometryD = core::ArmGeometry<double>;

inline void Require(bool ok, const std::string& message) {
  if (!ok) throw nb::value_error(message.c_str());
}

inline void RequireFinite(const MatX& x, const char* what) {
  Require(x.allFinite(),
          std::string(what) + ": must be finite (no NaN or inf)");
}

// A proper rotation within 1e-9: the Python layer re-orthonormalises user
// input before it gets here, so anything worse is a caller bug.
inline core::Mat3<double> ToRotation(const MatX& r,
                                     const char* what = "rotation") {
  Require(r.rows() == 3 && r.cols() == 3,
          std::string(what) + ": expected a 3x3 matrix");
  RequireFinite(r, what);
  const core::Mat3<double> m = r;
  const double err =
      (m.transpose() * m - core::Mat3<double>::Identity()).norm();
  Require(err < 1e-9 && m.determinant() > 0.0,
          std::string(what) + ": not a proper rotation (orthonormal, det +1)");
  return m;
}

inline core::Vec3<double> ToVec3(const VecX& v, const char* what) {
  Require(v.size() == 3, std::string(what) + ": expected 3 numbers");
  RequireFinite(v, what);
  return v;
}

inline core::JointVector<double> ToJoints(const ModuleGeometryD& g,
                                          const VecX& q) {
  Require(q.size() == g.dof(), "joint angles: a " + std::to_string(g.dof()) +
                                   "-DOF module takes " +
                                   std::to_string(g.dof()) + " angles, got " +
                                   std::to_string(q.size()));
  RequireFinite(q, "joint angles");
  return q;
}

inline core::CableVector<double> ToCableVector(const VecX& v, int m,
                                               const char* what) {
  Require(v.size() == m, std::string(what) + ": expected " + std::to_string(m) +
                             " values, got " + std::to_string(v.size()));
  RequireFinite(v, what);
  return v;
}

inline core::CablePoints<double> ToCablePoints(const MatX& pts,
                                               const char* what) {
  Require(pts.rows() == 3 && pts.cols() >= 1 && pts.cols() <= kMaxCables,
          std::string(what) +
              ": expected 3 x m with 1 <= m <= " + std::to_string(kMaxCables));
  RequireFinite(pts, what);
  return pts;
}

// A structure matrix A, n x m with n = 1 or 3 and m <= kMaxCables.
inline core::StructureMatrix<double> ToStructure(const MatX& a) {
  Require((a.rows() == 1 || a.rows() == 3) && a.cols() >= 1 &&
              a.cols() <= kMaxCables,
          "structure matrix: expected n x m with n in {1, 3} and 1 <= m <= " +
              std::to_string(kMaxCables));
  RequireFinite(a, "structure matrix");
  return a;
}

template <typename Derived>
inline MatX ToMatX(const Eigen::MatrixBase<Derived>& x) {
  return x;
}

inline const char* JointName(core::JointType t) {
  return t == core::JointType::kRevolute ? "revolute" : "spherical";
}

}  // namespace cdra::host

#endif  // CDRA_HOST_SRC_CONVERT_H_
