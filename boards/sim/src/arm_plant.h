// The coupled arm's plant (--arm): the three module plants, shoulder, elbow
// and wrist, joined by the gravity of their links and of the payload at the
// tool tip (arm_gravity.h). Before every plant step each platform is given
// the gravity moment of the pose at the start of that step (the same
// semi-implicit Euler as the cables' moment, module_plant.h).
//
// What the coupling leaves out (boards/sim/README.md, "The coupled arm"):
// each platform's dynamics are integrated relative to its module's base as
// if that base stood still; the base's motion enters only through the
// direction of gravity in it. A distal link loads the proximal platforms by
// its weight alone (quasi-static), not by its inertia: the shoulder's
// platform does not feel the forearm's acceleration.
#ifndef CDRA_BOARDS_SIM_ARM_PLANT_H_
#define CDRA_BOARDS_SIM_ARM_PLANT_H_

#include <array>

#include "arm_gravity.h"
#include "cdra/core/arm_geometry.h"
#include "module_plant.h"

namespace cdra::sim {

class ArmPlant {
 public:
  // `arm_mm`: the mounts and the tool of the chain (3.35), the links'
  // masses and the gravity (its module geometries are the plants'); `plants`
  // in core::ModuleIndex order, outliving this.
  ArmPlant(const core::ArmGeometry<double>& arm_mm,
           const std::array<ModulePlant*, core::kModuleCount>& plants);

  // A point mass at the tool tip (kg, >= 0), felt from the next step on.
  void set_payload_kg(double kg) { payload_kg_ = kg; }
  double payload_kg() const { return payload_kg_; }
  const core::ArmGeometry<double>& arm() const { return arm_mm_; }

  // Sets every plant's external moment to its gravity moment now.
  void ApplyGravity();

  // The true rotations and the true tool pose T_OF (core::ToolPose, mm).
  ModuleRotations rotations() const;
  core::RigidTransform<double> ToolPose() const;

 private:
  core::ArmGeometry<double> arm_mm_;
  std::array<ModulePlant*, core::kModuleCount> plants_;
  double payload_kg_ = 0.0;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_ARM_PLANT_H_
