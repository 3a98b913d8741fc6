// arm_ik.h: the arm IK by task decomposition (3.36-3.43), theta_os2 given or
// chosen by maximising the shoulder manipulability (3.42) under the joint
// limits and tension closure.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "cdra/core/arm_ik.h"
#include "convert.h"

namespace cdra::host {
namespace {

using ArmIkResultD = core::ArmIkResult<double>;

struct ReasonText {
  core::IkReason bit;
  const char* module;
  const char* condition;
};

// "module: condition", the form the CLI reports (docs/cli.md).
constexpr ReasonText kReasonTexts[] = {
    {core::kShoulderLimits, "shoulder", "joint limits exceeded"},
    {core::kShoulderClosure, "shoulder", "cables not tension-closed"},
    {core::kElbowLimits, "elbow", "joint limits exceeded"},
    {core::kElbowClosure, "elbow", "cables not tension-closed"},
    {core::kWristLimits, "wrist", "joint limits exceeded"},
    {core::kWristClosure, "wrist", "cables not tension-closed"},
};

std::vector<std::string> ReasonStrings(uint32_t bits) {
  std::vector<std::string> out;
  for (const ReasonText& r : kReasonTexts) {
    if (bits & r.bit) out.push_back(std::string(r.module) + ": " + r.condition);
  }
  return out;
}

core::RigidTransform<double> ToPose(const MatX& t) {
  Require((t.rows() == 4 || t.rows() == 3) && t.cols() == 4,
          "pose: expected a 3x4 or 4x4 matrix");
  return {ToRotation(t.topLeftCorner(3, 3), "pose rotation"),
          ToVec3(t.topRightCorner(3, 1), "pose translation")};
}

}  // namespace

void BindInverseKinematics(nb::module_& m) {
  nb::enum_<core::IkStatus>(
      m, "IkStatus", "OK, or UNREACHABLE: the wrist joint is out of reach.")
      .value("OK", core::IkStatus::kOk)
      .value("UNREACHABLE", core::IkStatus::kUnreachable);

  nb::class_<ArmIkResultD>(m, "ArmIkResult", "Result of the arm IK (arm_ik.h).")
      .def_ro("status", &ArmIkResultD::status)
      .def_prop_ro(
          "shoulder",
          [](const ArmIkResultD& r) { return VecX(r.joints.shoulder); },
          "(phi, theta, sigma), rad")
      .def_prop_ro(
          "elbow", [](const ArmIkResultD& r) { return r.joints.elbow; },
          "alpha, rad")
      .def_prop_ro(
          "wrist", [](const ArmIkResultD& r) { return VecX(r.joints.wrist); },
          "(phi, theta, sigma), rad")
      .def_prop_ro(
          "rotations",
          [](const ArmIkResultD& r) {
            std::vector<MatX> out;
            for (const auto& rot : r.rotation) out.push_back(rot);
            return out;
          },
          "R_OS, R_SE, R_EW, each in its module's base frame")
      .def_prop_ro(
          "lengths",
          [](const ArmIkResultD& r) {
            std::vector<VecX> out;
            for (const auto& l : r.lengths) out.push_back(l);
            return out;
          },
          "cable lengths of shoulder, elbow, wrist, mm")
      .def_ro("theta_os2", &ArmIkResultD::theta_os2, "rad")
      .def_ro("manipulability", &ArmIkResultD::manipulability,
              "shoulder m_J (3.42), mm")
      .def_ro("feasible", &ArmIkResultD::feasible)
      .def_ro("reason_bits", &ArmIkResultD::reasons)
      .def_prop_ro(
          "reasons",
          [](const ArmIkResultD& r) { return ReasonStrings(r.reasons); },
          "why infeasible, e.g. 'wrist: joint limits exceeded'");

  m.def(
      "arm_ik",
      [](const ArmGeometryD& a, const MatX& pose,
         std::optional<double> theta_os2, int samples) {
        Require(
            samples >= 1 && samples <= core::kMaxIkSamples,
            "samples: expected 1 to " + std::to_string(core::kMaxIkSamples));
        core::ArmIkOptions<double> options;
        options.optimise = !theta_os2.has_value();
        options.theta_os2 = theta_os2.value_or(0.0);
        options.samples = samples;
        Require(std::isfinite(options.theta_os2), "theta_os2: must be finite");
        return core::SolveArmIk(a, ToPose(pose), options);
      },
      nb::arg("arm"), nb::arg("pose"), nb::arg("theta_os2") = nb::none(),
      nb::arg("samples") = 72,
      "The arm IK (3.36-3.43) for the tool pose T_OF (3x4 or 4x4, mm). "
      "theta_os2 (rad) given, or "
      "None to maximise the shoulder manipulability over feasible postures.");
}

}  // namespace cdra::host
