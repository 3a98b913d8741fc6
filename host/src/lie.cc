// lie.h: SO(3)/SE(3) exp and log, Ad (3.5), ad (3.7) and the Lie bracket
// (3.3). Twists are (v, omega), mm/s and rad/s; transforms 4x4.
#include "cdra/core/lie.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {
namespace {

core::Vec6<double> ToTwist(const VecX& v) {
  Require(v.size() == 6, "twist: expected 6 numbers (v, omega)");
  RequireFinite(v, "twist");
  return v;
}

core::RigidTransform<double> ToRigid(const MatX& t) {
  Require(t.rows() == 4 && t.cols() == 4, "transform: expected a 4x4 matrix");
  return {ToRotation(t.topLeftCorner(3, 3), "transform rotation"),
          ToVec3(t.topRightCorner(3, 1), "transform translation")};
}

}  // namespace

void BindLie(nb::module_& m) {
  m.def(
      "exp_so3",
      [](const VecX& w) {
        return ToMatX(core::ExpSo3<double>(ToVec3(w, "w")));
      },
      nb::arg("w"), "Rodrigues' formula exp(w^).");
  m.def(
      "log_so3",
      [](const MatX& r) { return VecX(core::LogSo3<double>(ToRotation(r))); },
      nb::arg("rotation"), "The rotation vector of R, angle in [0, pi].");
  m.def(
      "exp_se3",
      [](const VecX& x) {
        return ToMatX(core::ExpSe3<double>(ToTwist(x)).Matrix());
      },
      nb::arg("twist"),
      "exp of the twist (v, omega) as a 4x4 transform (3.2).");
  m.def(
      "log_se3",
      [](const MatX& t) { return VecX(core::LogSe3<double>(ToRigid(t))); },
      nb::arg("transform"),
      "The twist (v, omega) whose exp is the 4x4 transform.");
  m.def(
      "adjoint",
      [](const MatX& t) { return ToMatX(core::Adjoint<double>(ToRigid(t))); },
      nb::arg("transform"), "Ad_X = [R p^R; 0 R] (3.5), 6x6.");
  m.def(
      "twist_adjoint",
      [](const VecX& x) {
        return ToMatX(core::TwistAdjoint<double>(ToTwist(x)));
      },
      nb::arg("twist"), "ad_X = [w^ v^; 0 w^] (3.7), 6x6.");
  m.def(
      "lie_bracket",
      [](const VecX& x, const VecX& y) {
        return VecX(core::LieBracket<double>(ToTwist(x), ToTwist(y)));
      },
      nb::arg("x"), nb::arg("y"),
      "[x, y] = (w1 x v2 - w2 x v1, w1 x w2) (3.3).");
}

}  // namespace cdra::host
