// module_joints.h (joint coordinates from a platform orientation) and
// manipulability.h (3.42).
#include "cdra/core/module_joints.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "cdra/core/manipulability.h"
#include "convert.h"

namespace cdra::host {

void BindModuleJoints(nb::module_& m) {
  m.def(
      "module_joints",
      [](const ModuleGeometryD& g, const MatX& r) {
        return VecX(core::ModuleJoints(g, ToRotation(r)));
      },
      nb::arg("module"), nb::arg("rotation"),
      "Joint coordinates of a platform orientation: alpha of Ry(alpha), or "
      "(phi, theta, sigma).");
  m.def(
      "manipulability",
      [](const ModuleGeometryD& g, const MatX& r) {
        return core::Manipulability(g, ToRotation(r));
      },
      nb::arg("module"), nb::arg("rotation"),
      "m_J = sqrt(det(J^T J)) (3.42), J = J_// (3.21), mm.");
}

}  // namespace cdra::host
