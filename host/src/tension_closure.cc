// tension_closure.h: the convex-approach verdict of §4.3.3.
#include "cdra/core/tension_closure.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <string>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {

void BindTensionClosure(nb::module_& m) {
  nb::enum_<core::ClosureVerdict>(m, "ClosureVerdict",
                                  "Verdict of the §4.3.3 tension-closure test.")
      .value("CLOSED", core::ClosureVerdict::kClosed)
      .value("TOO_FEW_CABLES", core::ClosureVerdict::kTooFewCables)
      .value("RANK_DEFICIENT", core::ClosureVerdict::kRankDeficient)
      .value("SUPPORTING_HYPERPLANE",
             core::ClosureVerdict::kSupportingHyperplane);
  m.def(
      "tension_closure",
      [](const MatX& a) { return core::TensionClosure(ToStructure(a)); },
      nb::arg("structure_matrix"),
      "Tension-closure verdict of a structure matrix A (n x m, n in {1, 3}) by "
      "§4.3.3.");
  m.def(
      "verdict_text",
      [](core::ClosureVerdict v) { return std::string(core::ToString(v)); },
      nb::arg("verdict"), "A human sentence for a verdict.");
  m.def(
      "induced_dots",
      [](const MatX& a, int j, int k) {
        const core::StructureMatrix<double> s = ToStructure(a);
        Require(s.rows() == 3, "induced_dots: needs a 3 x m structure matrix");
        Require(j >= 0 && k >= 0 && j < s.cols() && k < s.cols() && j != k,
                "induced_dots: j and k must be distinct column indices");
        return VecX(core::InducedDots(s, j, k));
      },
      nb::arg("structure_matrix"), nb::arg("j"), nb::arg("k"),
      "w = {v . a_q, q != j, k} with v = a_j x a_k (§4.3.3 step 2, Table "
      "4.1).");
}

}  // namespace cdra::host
