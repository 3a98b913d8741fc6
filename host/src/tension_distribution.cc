// tension_distribution.h: the optimal cable tensions of the hybrid law
// (§5.3.1, 5.1-5.2), the same template the module controller runs, here in
// double.
#include "cdra/core/tension_distribution.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <string>
#include <vector>

#include "bindings.h"
#include "cdra/core/stiff_tensions.h"
#include "convert.h"

namespace cdra::host {
namespace {

using TensionSolutionD = core::TensionSolution<double>;
using StiffTensionsD = core::StiffTensions<double>;

core::WrenchVector<double> ToMoment(const core::StructureMatrix<double>& a,
                                    const VecX& d) {
  Require(d.size() == a.rows(), "moment D: expected " +
                                    std::to_string(a.rows()) + " values, got " +
                                    std::to_string(d.size()));
  RequireFinite(d, "moment D");
  return d;
}

// The core leaves the bounds to its callers (the firmware's are validated
// parameters): a NaN would make every KKT check fail and read as
// "infeasible".
void RequireBounds(double t_min, double t_max) {
  Require(std::isfinite(t_min) && std::isfinite(t_max),
          "tension bounds: must be finite");
  Require(t_min < t_max, "tension bounds: t_min must be below t_max");
}

int Cables(const TensionSolutionD& s) {
  return static_cast<int>(s.tensions.size());
}

}  // namespace

void BindTensionDistribution(nb::module_& m) {
  nb::enum_<core::TensionStatus>(m, "TensionStatus",
                                 "Outcome of the optimal-tension solve.")
      .value("OPTIMAL", core::TensionStatus::kOptimal)
      .value("INFEASIBLE", core::TensionStatus::kInfeasible)
      .value("SINGULAR", core::TensionStatus::kSingular);

  nb::class_<TensionSolutionD>(
      m, "TensionSolution",
      "Optimal tensions with their KKT certificate (tension_distribution.h).")
      .def_ro("status", &TensionSolutionD::status)
      .def_prop_ro(
          "tensions",
          [](const TensionSolutionD& s) { return VecX(s.tensions); },
          "N, m values (valid when OPTIMAL)")
      .def_prop_ro(
          "bounds",
          [](const TensionSolutionD& s) {
            std::vector<int> out;
            for (int i = 0; i < Cables(s); ++i) {
              out.push_back(static_cast<int>(s.bound[i]));
            }
            return out;
          },
          "per cable: -1 on t_min, 0 free, +1 on t_max")
      .def_prop_ro(
          "multipliers",
          [](const TensionSolutionD& s) { return VecX(s.multipliers); },
          "KKT multipliers nu_i, N: >= 0 on t_min, <= 0 on t_max, 0 free")
      .def_ro("active", &TensionSolutionD::active, "cables on a bound")
      .def_ro("max_violation", &TensionSolutionD::max_violation,
              "largest bound violation, N (the certificate)")
      .def_ro("max_wrong_sign", &TensionSolutionD::max_wrong_sign,
              "largest multiplier of the wrong sign, N (the certificate)");

  m.def(
      "optimal_tensions",
      [](const MatX& a, const VecX& d, double t_min, double t_max,
         const VecX& target) {
        const core::StructureMatrix<double> s = ToStructure(a);
        RequireBounds(t_min, t_max);
        return core::OptimalTensions(
            s, ToMoment(s, d), t_min, t_max,
            ToCableVector(target, static_cast<int>(s.cols()), "target"));
      },
      nb::arg("structure_matrix"), nb::arg("moment"), nb::arg("t_min"),
      nb::arg("t_max"), nb::arg("target"),
      "The tensions T closest to `target` with A T = D and t_min <= T <= "
      "t_max (§5.3.1, 5.1-5.2), exact, with a KKT certificate.");
  m.def(
      "minimum_norm_tensions",
      [](const MatX& a, const VecX& d, double t_min, double t_max) {
        const core::StructureMatrix<double> s = ToStructure(a);
        RequireBounds(t_min, t_max);
        return core::MinimumNormTensions(s, ToMoment(s, d), t_min, t_max);
      },
      nb::arg("structure_matrix"), nb::arg("moment"), nb::arg("t_min"),
      nb::arg("t_max"),
      "The minimum-norm tensions within [t_min, t_max] that balance D (A T = "
      "D), as the controller computes them (§5.3.1, after 5.2).");

  nb::class_<StiffTensionsD>(
      m, "StiffTensions",
      "The optimum for a stiffness target (stiff_tensions.h).")
      .def_ro("solution", &StiffTensionsD::solution,
              "the minimum-norm optimum at `level`")
      .def_ro("level", &StiffTensionsD::level,
              "the lower level it was found at, N")
      .def_ro("stiffness", &StiffTensionsD::stiffness,
              "lambda_min(K) at the solution, N mm/rad (0 if infeasible)")
      .def_ro("target_met", &StiffTensionsD::target_met);
  m.def(
      "tensions_for_stiffness",
      [](const MatX& a, const VecX& d, const VecX& lengths, double k_prime,
         double t_min, double t_max, double target) {
        const core::StructureMatrix<double> s = ToStructure(a);
        RequireBounds(t_min, t_max);
        Require(std::isfinite(k_prime) && k_prime > 0.0,
                "cable stiffness k': must be a positive number of N");
        Require(std::isfinite(target) && target >= 0.0,
                "stiffness target: must be a number >= 0 (N mm/rad)");
        const int m = static_cast<int>(s.cols());
        return core::TensionsForStiffness(s, ToMoment(s, d),
                                          ToCableVector(lengths, m, "lengths"),
                                          k_prime, t_min, t_max, target);
      },
      nb::arg("structure_matrix"), nb::arg("moment"), nb::arg("lengths"),
      nb::arg("k_prime"), nb::arg("t_min"), nb::arg("t_max"), nb::arg("target"),
      "The minimum-norm tensions at the lowest lower level in [t_min, t_max] "
      "whose stiffness lambda_min(A diag((k' + t_i)/l_i) A^T) reaches "
      "`target` (N mm/rad), as the controller's 0x2070 sub 3 does.");
  m.def(
      "minimum_stiffness",
      [](const MatX& a, const VecX& lengths, double k_prime,
         const VecX& tensions) {
        const core::StructureMatrix<double> s = ToStructure(a);
        const int m = static_cast<int>(s.cols());
        return core::MinimumStiffness<double>(
            core::Stiffness(s, ToCableVector(lengths, m, "lengths"), k_prime,
                            ToCableVector(tensions, m, "tensions")));
      },
      nb::arg("structure_matrix"), nb::arg("lengths"), nb::arg("k_prime"),
      nb::arg("tensions"),
      "lambda_min of K = A diag((k' + t_i)/l_i) A^T (4.11-4.14 with the "
      "tension term kept), N mm/rad.");
}

}  // namespace cdra::host
