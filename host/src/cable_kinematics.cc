// cable_kinematics.h: module rotation, cable lengths and unit vectors
// (3.12-3.13), the Jacobian J_// and its rate (3.20-3.22), the structure
// matrix A = -J_//^T (4.1-4.2).
#include "cdra/core/cable_kinematics.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {

void BindCableKinematics(nb::module_& m) {
  m.def(
      "module_rotation",
      [](const ModuleGeometryD& g, const VecX& q) {
        return ToMatX(core::ModuleRotation(g, ToJoints(g, q)));
      },
      nb::arg("module"), nb::arg("q"),
      "Platform orientation from joint coordinates: Ry(alpha) (3.11) or "
      "Rz(phi) Ry(theta) Rz(sigma - phi) (3.23).");
  m.def(
      "cable_lengths",
      [](const ModuleGeometryD& g, const MatX& r) {
        return VecX(core::CableLengths(g, ToRotation(r)));
      },
      nb::arg("module"), nb::arg("rotation"), "Cable lengths l_i (3.13), mm.");
  m.def(
      "cable_unit_vectors",
      [](const ModuleGeometryD& g, const MatX& r) {
        return ToMatX(core::ComputeCables(g, ToRotation(r)).unit);
      },
      nb::arg("module"), nb::arg("rotation"),
      "Unit cable vectors (base point -> platform point), base axes, 3 x m.");
  m.def(
      "jacobian",
      [](const ModuleGeometryD& g, const MatX& r) {
        return ToMatX(core::Jacobian(g, core::ComputeCables(g, ToRotation(r))));
      },
      nb::arg("module"), nb::arg("rotation"),
      "J_// (3.21), m x n: L_dot = J_// omega, rows (p_i x l_i)^T, mm.");
  m.def(
      "jacobian_rate",
      [](const ModuleGeometryD& g, const MatX& r, const VecX& omega) {
        return ToMatX(core::JacobianRate(
            g, core::ComputeCables(g, ToRotation(r)), ToVec3(omega, "omega")));
      },
      nb::arg("module"), nb::arg("rotation"), nb::arg("omega"),
      "dJ_//,dt (3.22) at angular velocity omega (base axes, rad/s), m x n.");
  m.def(
      "structure_matrix",
      [](const ModuleGeometryD& g, const MatX& r) {
        return ToMatX(
            core::Structure(g, core::ComputeCables(g, ToRotation(r))));
      },
      nb::arg("module"), nb::arg("rotation"),
      "The cable structure matrix A = -J_//^T (4.1-4.2), n x m, columns l_i x "
      "p_i.");
}

}  // namespace cdra::host
