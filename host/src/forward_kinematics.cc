// Forward kinematics: module_fk.h (and its three methods, fk_revolute.h,
// fk_tetrahedron.h, fk_numeric.h) and arm_fk.h. Every result carries the
// residual max_i |l_i(R) - l_i| over all m cables (mm).
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "cdra/core/arm_fk.h"
#include "cdra/core/fk_numeric.h"
#include "cdra/core/fk_result.h"
#include "cdra/core/fk_revolute.h"
#include "cdra/core/fk_tetrahedron.h"
#include "cdra/core/module_fk.h"
#include "convert.h"

namespace cdra::host {
namespace {

using ModuleFkResultD = core::ModuleFkResult<double>;
using ArmFkResultD = core::ArmFkResult<double>;

// Like ToRotation, but NaN-tolerant: failed FK results report NaN poses.
MatX RotationOut(const core::Mat3<double>& r) { return r; }

core::Mat3<double> GuessOrIdentity(const std::optional<MatX>& guess) {
  return guess ? ToRotation(*guess, "initial_guess")
               : core::Mat3<double>::Identity();
}

// The core reports kBadInput for a wrong count or a non-finite length; only
// the fixed capacity must be guarded here.
core::CableVector<double> ToLengths(const VecX& lengths) {
  Require(lengths.size() >= 1 && lengths.size() <= kMaxCables,
          "lengths: expected 1 to " + std::to_string(kMaxCables) + " values");
  return lengths;
}

void BindResults(nb::module_& m) {
  nb::enum_<core::FkStatus>(
      m, "FkStatus", "Outcome of a forward-kinematics solve (fk_result.h).")
      .value("OK", core::FkStatus::kOk)
      .value("NO_SOLUTION", core::FkStatus::kNoSolution)
      .value("NOT_CONVERGED", core::FkStatus::kNotConverged)
      .value("BAD_INPUT", core::FkStatus::kBadInput);
  m.def(
      "fk_status_text",
      [](core::FkStatus s) { return std::string(core::ToString(s)); },
      nb::arg("status"), "A human sentence for an FK status.");

  nb::class_<ModuleFkResultD>(m, "ModuleFkResult",
                              "FK of one module (fk_result.h).")
      .def_ro("status", &ModuleFkResultD::status)
      .def_prop_ro(
          "rotation",
          [](const ModuleFkResultD& r) { return RotationOut(r.rotation); })
      .def_ro("residual", &ModuleFkResultD::residual,
              "max_i |l_i(R) - l_i| over all m cables, mm")
      .def_ro("tension_closed", &ModuleFkResultD::tension_closed)
      .def_ro("candidates", &ModuleFkResultD::candidates)
      .def_ro("iterations", &ModuleFkResultD::iterations);

  nb::class_<ArmFkResultD>(m, "ArmFkResult", "FK of the arm (arm_fk.h).")
      .def_ro("status", &ArmFkResultD::status, "the worst module's status")
      .def_prop_ro(
          "tool_pose",
          [](const ArmFkResultD& r) { return ToMatX(r.tool_pose.Matrix()); })
      .def_prop_ro(
          "rotations",
          [](const ArmFkResultD& r) {
            std::vector<MatX> out;
            for (const auto& rot : r.rotation) out.push_back(RotationOut(rot));
            return out;
          },
          "R_OS, R_SE, R_EW (NaN for a module without a pose)")
      .def_ro("residual", &ArmFkResultD::residual,
              "max over the modules' residuals, mm")
      .def_ro("tension_closed", &ArmFkResultD::tension_closed);
}

}  // namespace

void BindForwardKinematics(nb::module_& m) {
  BindResults(m);
  m.def(
      "module_fk",
      [](const ModuleGeometryD& g, const VecX& lengths,
         const std::optional<MatX>& guess) {
        return core::SolveModuleFk(g, ToLengths(lengths),
                                   GuessOrIdentity(guess));
      },
      nb::arg("module"), nb::arg("lengths"),
      nb::arg("initial_guess") = nb::none(),
      "FK of one module by the best method its geometry allows (module_fk.h); "
      "initial_guess "
      "(default identity) is used only by the numeric path.");
  m.def(
      "revolute_fk",
      [](const ModuleGeometryD& g, const VecX& lengths) {
        Require(g.type == core::JointType::kRevolute,
                "revolute_fk: needs a revolute module");
        return core::SolveRevoluteFk(g, ToLengths(lengths));
      },
      nb::arg("module"), nb::arg("lengths"),
      "The 1-DOF closed form (3.14-3.18).");
  m.def(
      "tetrahedron_fk",
      [](const ModuleGeometryD& g, const VecX& lengths) {
        return core::SolveTetrahedronFk(g, ToLengths(lengths));
      },
      nb::arg("module"), nb::arg("lengths"),
      "The tetrahedron closed form (3.24-3.30); BAD_INPUT if the module has no "
      "such plan.");
  m.def(
      "supports_tetrahedron_fk",
      [](const ModuleGeometryD& g) { return core::SupportsTetrahedronFk(g); },
      nb::arg("module"),
      "Whether the module's cables share platform points pairwise as the "
      "closed form needs.");
  m.def(
      "numeric_fk",
      [](const ModuleGeometryD& g, const VecX& lengths,
         const std::optional<MatX>& guess, int max_iterations) {
        Require(max_iterations >= 1, "max_iterations: must be at least 1");
        return core::SolveNumericFk(g, ToLengths(lengths),
                                    GuessOrIdentity(guess), max_iterations);
      },
      nb::arg("module"), nb::arg("lengths"),
      nb::arg("initial_guess") = nb::none(),
      nb::arg("max_iterations") = core::kNumericFkMaxIterations,
      "Levenberg-Marquardt FK on SO(3) from initial_guess (fk_numeric.h).");
  m.def(
      "arm_fk",
      [](const ArmGeometryD& a, const std::vector<VecX>& lengths,
         const std::optional<std::vector<MatX>>& guesses) {
        Require(lengths.size() == core::kModuleCount,
                "lengths: expected three vectors (shoulder, elbow, wrist)");
        core::CableVector<double> l[core::kModuleCount];
        core::Mat3<double> g[core::kModuleCount];
        for (int k = 0; k < core::kModuleCount; ++k) {
          l[k] = ToLengths(lengths[k]);
          g[k] = core::Mat3<double>::Identity();
        }
        if (guesses) {
          Require(guesses->size() == core::kModuleCount,
                  "initial_guesses: expected three rotations (shoulder, elbow, "
                  "wrist)");
          for (int k = 0; k < core::kModuleCount; ++k)
            g[k] = ToRotation((*guesses)[k], "initial_guess");
        }
        return core::SolveArmFk(a, l, g);
      },
      nb::arg("arm"), nb::arg("lengths"),
      nb::arg("initial_guesses") = nb::none(),
      "FK of the arm (arm_fk.h): each module from its own lengths, then the "
      "chain (3.35).");
}

}  // namespace cdra::host
