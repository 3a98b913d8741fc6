// Statics beyond the closure verdict: the null-space approach (null_space.h,
// 4.6-4.8) and stiffness with its SCI (stiffness.h, 4.11-4.14, §4.6.2).
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "cdra/core/null_space.h"
#include "cdra/core/stiffness.h"
#include "convert.h"

namespace cdra::host {
namespace {

core::WrenchVector<double> ToWrench(const core::StructureMatrix<double>& a,
                                    const VecX& w) {
  Require(w.size() == a.rows(),
          "wrench: expected " + std::to_string(a.rows()) + " values");
  RequireFinite(w, "wrench");
  return w;
}

}  // namespace

void BindStatics(nb::module_& m) {
  m.def(
      "null_space",
      [](const MatX& a) { return ToMatX(core::NullSpace(ToStructure(a))); },
      nb::arg("structure_matrix"),
      "Unit null vectors of A, m x (m - rank A), from its reduced row-echelon "
      "form (4.7-4.8, §4.3.5).");
  m.def(
      "pseudo_inverse",
      [](const MatX& a) { return ToMatX(core::PseudoInverse(ToStructure(a))); },
      nb::arg("structure_matrix"),
      "A# = A^T (A A^T)^-1 (4.6), m x n; needs rank(A) = n.");
  m.def(
      "particular_tension",
      [](const MatX& a, const VecX& w) {
        const core::StructureMatrix<double> s = ToStructure(a);
        return VecX(core::ParticularTension(s, ToWrench(s, w)));
      },
      nb::arg("structure_matrix"), nb::arg("wrench"),
      "The least-norm tensions A# W of (4.6) balancing the wrench W (N, N "
      "mm).");
  m.def(
      "homogeneous_tension",
      [](const MatX& a, const VecX& z) {
        const core::StructureMatrix<double> s = ToStructure(a);
        return VecX(core::HomogeneousTension(
            s, ToCableVector(z, static_cast<int>(s.cols()), "z")));
      },
      nb::arg("structure_matrix"), nb::arg("z"),
      "(I - A# A) Z of (4.6): Z projected onto the null space of A.");
  m.def(
      "stiffness",
      [](const MatX& a, const VecX& lengths, double k_prime) {
        const core::StructureMatrix<double> s = ToStructure(a);
        return ToMatX(core::Stiffness(
            s, ToCableVector(lengths, static_cast<int>(s.cols()), "lengths"),
            k_prime));
      },
      nb::arg("structure_matrix"), nb::arg("lengths"), nb::arg("k_prime") = 1.0,
      "K = k' A L^-1 A^T (4.12), k_i = k' / l_i (4.11).");
  m.def(
      "stiffness_condition_index",
      [](const MatX& k) {
        Require((k.rows() == 1 && k.cols() == 1) ||
                    (k.rows() == 3 && k.cols() == 3),
                "stiffness: expected a 1x1 or 3x3 matrix");
        RequireFinite(k, "stiffness");
        return core::StiffnessConditionIndex<double>(k);
      },
      nb::arg("stiffness"),
      "SCI = sigma_min / sigma_max of K (§4.6.2), in [0, 1].");
}

}  // namespace cdra::host
