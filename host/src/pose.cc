// Input poses: the nearest proper rotation to a near-orthonormal matrix (the
// orthogonal Procrustes solution), for rotations printed to four decimals as
// in Table 3.1. Host-only input cleaning, kept in C++ because numpy's
// per-call overhead dominated the IK's cost through the Python API.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/tuple.h>

#include <Eigen/LU>  // determinant
#include <Eigen/SVD>
#include <tuple>

#include "bindings.h"

namespace cdra::host {
namespace {

using Mat3d = Eigen::Matrix3d;

// (nearest rotation, ||R^T R - I||_F, det R).
std::tuple<Mat3d, double, double> NearestRotation(const Mat3d& r) {
  const double err = (r.transpose() * r - Mat3d::Identity()).norm();
  const Eigen::JacobiSVD<Mat3d> svd(r,
                                    Eigen::ComputeFullU | Eigen::ComputeFullV);
  return {svd.matrixU() * svd.matrixV().transpose(), err, r.determinant()};
}

}  // namespace

void BindPose(nanobind::module_& m) {
  m.def("nearest_rotation", &NearestRotation, nanobind::arg("r"),
        "(R', err, det): the proper rotation R' nearest to r (Frobenius), with "
        "||r^T r - I||_F and det r so the caller can reject bad input. R' is "
        "meaningful only for det r > 0.");
}

}  // namespace cdra::host
