// ModuleGeometry<double> and ArmGeometry<double> as Python classes, built
// from validated arrays (the Python side validates arm files first, see
// cdra/arm_file.py; these checks guard the core's preconditions).
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {
namespace {

using Transform = std::pair<MatX, VecX>;
using Mass = std::pair<double, VecX>;  // kg, centre of mass (mm)

ModuleGeometryD MakeModule(const std::string& joint, const MatX& base,
                           const MatX& platform, const VecX& lower,
                           const VecX& upper) {
  Require(joint == "revolute" || joint == "spherical",
          "joint: expected 'revolute' or 'spherical', got '" + joint + "'");
  ModuleGeometryD g;
  g.type = joint == "revolute" ? core::JointType::kRevolute
                               : core::JointType::kSpherical;
  g.base = ToCablePoints(base, "base");
  g.platform = ToCablePoints(platform, "platform");
  Require(g.base.cols() == g.platform.cols(),
          "base and platform: need the same number of cables");
  // n + 1 cables at least (§3.1.2).
  Require(g.cables() >= g.dof() + 1, "cables: a " + std::to_string(g.dof()) +
                                         "-DOF module needs at least " +
                                         std::to_string(g.dof() + 1));
  g.limits.lower = ToVec3(lower, "lower");
  g.limits.upper = ToVec3(upper, "upper");
  return g;
}

core::RigidTransform<double> ToTransform(const Transform& t, const char* what) {
  return {ToRotation(t.first, what), ToVec3(t.second, what)};
}

// The link masses and gravity are optional (an arm without them is
// massless): the kinematics do not need them, the statics of gravity.h do.
ArmGeometryD MakeArm(const std::vector<ModuleGeometryD>& modules,
                     const std::vector<Transform>& mounts,
                     const Transform& tool, const std::vector<Mass>& masses,
                     const VecX& gravity) {
  Require(
      modules.size() == core::kModuleCount &&
          mounts.size() == core::kModuleCount,
      "arm: expected three modules (shoulder, elbow, wrist) and three mounts");
  Require(modules[core::kShoulder].type == core::JointType::kSpherical &&
              modules[core::kElbow].type == core::JointType::kRevolute &&
              modules[core::kWrist].type == core::JointType::kSpherical,
          "arm: modules must be spherical, revolute, spherical (§3.4)");
  ArmGeometryD a;
  for (int i = 0; i < core::kModuleCount; ++i) {
    a.module[i] = modules[i];
    a.mount[i] = ToTransform(mounts[i], "mount");
  }
  a.tool = ToTransform(tool, "tool");
  Require(masses.empty() || masses.size() == core::kModuleCount,
          "masses: expected none or three (shoulder, elbow, wrist)");
  for (size_t i = 0; i < masses.size(); ++i) {
    Require(std::isfinite(masses[i].first) && masses[i].first >= 0.0,
            "masses: kg must be finite and >= 0");
    a.link[i].kg = masses[i].first;
    a.link[i].com = ToVec3(masses[i].second, "centre of mass");
  }
  a.gravity = ToVec3(gravity, "gravity");
  return a;
}

Transform FromTransform(const core::RigidTransform<double>& t) {
  return {t.R, t.p};
}

}  // namespace

void BindGeometry(nb::module_& m) {
  nb::class_<ModuleGeometryD>(
      m, "ModuleGeometry",
      "One CDPM module (§3.2, §3.3): joint type, cable points "
      "(3 x m, mm, from the joint centre) and joint limits (rad).")
      .def(nb::new_(&MakeModule), nb::arg("joint"), nb::arg("base"),
           nb::arg("platform"), nb::arg("lower"), nb::arg("upper"))
      .def_prop_ro("joint",
                   [](const ModuleGeometryD& g) {
                     return std::string(JointName(g.type));
                   })
      .def_prop_ro("dof", &ModuleGeometryD::dof)
      .def_prop_ro("cables", &ModuleGeometryD::cables)
      .def_prop_ro("base",
                   [](const ModuleGeometryD& g) { return ToMatX(g.base); })
      .def_prop_ro("platform",
                   [](const ModuleGeometryD& g) { return ToMatX(g.platform); })
      .def_prop_ro(
          "lower",
          [](const ModuleGeometryD& g) { return VecX(g.limits.lower); })
      .def_prop_ro(
          "upper",
          [](const ModuleGeometryD& g) { return VecX(g.limits.upper); })
      .def(
          "within_limits",
          [](const ModuleGeometryD& g, const VecX& q) {
            return core::WithinLimits(g, ToJoints(g, q));
          },
          nb::arg("q"),
          "Whether joint coordinates q lie within the limits (module.h).");

  nb::class_<ArmGeometryD>(
      m, "ArmGeometry",
      "The 7-DOF arm (§3.4): shoulder, elbow, wrist and the fixed mounts "
      "(previous body -> module base frame) and tool transforms (R, p).")
      .def(nb::new_(&MakeArm), nb::arg("modules"), nb::arg("mounts"),
           nb::arg("tool"), nb::arg("masses") = std::vector<Mass>(),
           nb::arg("gravity") = VecX(VecX::Zero(3)))
      .def(
          "module",
          [](const ArmGeometryD& a, int i) {
            Require(i >= 0 && i < core::kModuleCount,
                    "module index: expected 0, 1 or 2");
            return a.module[i];
          },
          nb::arg("index"))
      .def(
          "mount",
          [](const ArmGeometryD& a, int i) {
            Require(i >= 0 && i < core::kModuleCount,
                    "mount index: expected 0, 1 or 2");
            return FromTransform(a.mount[i]);
          },
          nb::arg("index"))
      .def_prop_ro("tool",
                   [](const ArmGeometryD& a) { return FromTransform(a.tool); })
      .def_prop_ro("masses",
                   [](const ArmGeometryD& a) {
                     std::vector<Mass> out;
                     for (const auto& l : a.link) out.emplace_back(l.kg, l.com);
                     return out;
                   })
      .def_prop_ro("gravity",
                   [](const ArmGeometryD& a) { return VecX(a.gravity); });

  m.def(
      "tool_pose",
      [](const ArmGeometryD& a, const MatX& r_s, const MatX& r_e,
         const MatX& r_w) {
        return ToMatX(core::ToolPose(a, ToRotation(r_s, "R_OS"),
                                     ToRotation(r_e, "R_SE"),
                                     ToRotation(r_w, "R_EW"))
                          .Matrix());
      },
      nb::arg("arm"), nb::arg("r_os"), nb::arg("r_se"), nb::arg("r_ew"),
      "The forward chain (3.35): the 4x4 tool pose T_OF from the three module "
      "rotations.");
}

}  // namespace cdra::host
