// gravity.h: the known moment each module's cables must exert to hold the
// distal links and a payload at the tool point (A t = D, 4.1), the same
// template the module controllers run, here in double.
#include "cdra/core/gravity.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <vector>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {

void BindGravity(nb::module_& m) {
  m.def(
      "known_moments",
      [](const ArmGeometryD& a, const VecX& shoulder, double elbow,
         const VecX& wrist, double payload_kg) {
        Require(std::isfinite(elbow), "joint angles: elbow must be finite");
        Require(std::isfinite(payload_kg) && payload_kg >= 0.0,
                "payload: expected a finite mass >= 0 kg");
        core::ArmJoints<double> q;
        q.shoulder = ToVec3(shoulder, "shoulder angles");
        q.elbow = elbow;
        q.wrist = ToVec3(wrist, "wrist angles");
        const core::GravityMoments<double> d =
            core::KnownMoments(a, q, payload_kg);
        std::vector<VecX> out;
        for (const auto& di : d.d) out.emplace_back(di);
        return out;
      },
      nb::arg("arm"), nb::arg("shoulder"), nb::arg("elbow"), nb::arg("wrist"),
      nb::arg("payload_kg"),
      "D_known per module (shoulder 3, elbow 1, wrist 3 values; N mm, each "
      "in its base frame): the moment its cables must exert to hold the "
      "distal links and the payload (gravity.h).");
  m.def(
      "potential_energy",
      [](const ArmGeometryD& a, const VecX& shoulder, double elbow,
         const VecX& wrist, double payload_kg) {
        core::ArmJoints<double> q;
        q.shoulder = ToVec3(shoulder, "shoulder angles");
        q.elbow = elbow;
        q.wrist = ToVec3(wrist, "wrist angles");
        return core::PotentialEnergy(a, q, payload_kg);
      },
      nb::arg("arm"), nb::arg("shoulder"), nb::arg("elbow"), nb::arg("wrist"),
      nb::arg("payload_kg"),
      "V = -sum m_j g . x_j - m_p g . x_F, N mm (gravity.h).");
}

}  // namespace cdra::host
