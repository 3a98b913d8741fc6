// arm_velocity.h: module spooling rates <-> angular velocity and
// acceleration (3.20-3.22, App. B) and the tool's spatial twist and its rate
// (3.46-3.47). Rotations are each module's, in its base frame.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/vector.h>

#include <vector>

#include "bindings.h"
#include "cdra/core/arm_velocity.h"
#include "convert.h"

namespace cdra::host {
namespace {

using Rotations = core::Mat3<double>[core::kModuleCount];
using Rates = core::CableVector<double>[core::kModuleCount];

void ToArmState(const ArmGeometryD& a, const std::vector<MatX>& rotations,
                const std::vector<VecX>& rates, const char* what, Rotations& r,
                Rates& l) {
  Require(rotations.size() == core::kModuleCount &&
              rates.size() == core::kModuleCount,
          std::string("rotations and ") + what +
              ": expected three each (shoulder, elbow, wrist)");
  for (int k = 0; k < core::kModuleCount; ++k) {
    r[k] = ToRotation(rotations[k]);
    l[k] = ToCableVector(rates[k], a.module[k].cables(), what);
  }
}

}  // namespace

void BindVelocity(nb::module_& m) {
  m.def(
      "cable_rates",
      [](const ModuleGeometryD& g, const MatX& r, const VecX& omega) {
        return VecX(core::CableRates(g, core::ComputeCables(g, ToRotation(r)),
                                     ToVec3(omega, "omega")));
      },
      nb::arg("module"), nb::arg("rotation"), nb::arg("omega"),
      "Spooling rates L_dot = J_// omega (3.20-3.21), mm/s.");
  m.def(
      "module_angular_velocity",
      [](const ModuleGeometryD& g, const MatX& r, const VecX& l_dot) {
        return VecX(core::ModuleAngularVelocity(
            g, core::ComputeCables(g, ToRotation(r)),
            ToCableVector(l_dot, g.cables(), "l_dot")));
      },
      nb::arg("module"), nb::arg("rotation"), nb::arg("l_dot"),
      "omega = J_//^# L_dot (B.3-B.7), base axes, rad/s.");
  m.def(
      "cable_accelerations",
      [](const ModuleGeometryD& g, const MatX& r, const VecX& omega,
         const VecX& omega_dot) {
        return VecX(core::CableAccelerations(
            g, core::ComputeCables(g, ToRotation(r)), ToVec3(omega, "omega"),
            ToVec3(omega_dot, "omega_dot")));
      },
      nb::arg("module"), nb::arg("rotation"), nb::arg("omega"),
      nb::arg("omega_dot"),
      "L_ddot = J_// omega_dot + J_//_dot omega (3.22), mm/s^2.");
  m.def(
      "module_angular_acceleration",
      [](const ModuleGeometryD& g, const MatX& r, const VecX& omega,
         const VecX& l_ddot) {
        return VecX(core::ModuleAngularAcceleration(
            g, core::ComputeCables(g, ToRotation(r)), ToVec3(omega, "omega"),
            ToCableVector(l_ddot, g.cables(), "l_ddot")));
      },
      nb::arg("module"), nb::arg("rotation"), nb::arg("omega"),
      nb::arg("l_ddot"),
      "omega_dot = J_//^# (L_ddot - J_//_dot omega) (B.12-B.16), rad/s^2.");
  m.def(
      "tool_twist",
      [](const ArmGeometryD& a, const std::vector<MatX>& rotations,
         const std::vector<VecX>& l_dot) {
        Rotations r;
        Rates l;
        ToArmState(a, rotations, l_dot, "l_dot", r, l);
        return VecX(core::ToolTwist(a, r, l));
      },
      nb::arg("arm"), nb::arg("rotations"), nb::arg("l_dot"),
      "The tool's spatial twist V_OF^s = (v, omega) (3.46, B.1).");
  m.def(
      "tool_acceleration",
      [](const ArmGeometryD& a, const std::vector<MatX>& rotations,
         const std::vector<VecX>& l_dot, const std::vector<VecX>& l_ddot) {
        Rotations r;
        Rates l;
        Rates ll;
        ToArmState(a, rotations, l_dot, "l_dot", r, l);
        ToArmState(a, rotations, l_ddot, "l_ddot", r, ll);
        return VecX(core::ToolAcceleration(a, r, l, ll));
      },
      nb::arg("arm"), nb::arg("rotations"), nb::arg("l_dot"), nb::arg("l_ddot"),
      "dV_OF^s/dt (3.47, B.8).");
}

}  // namespace cdra::host
