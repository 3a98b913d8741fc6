// One registration function per bound concept; main.cc calls them all.
#ifndef CDRA_HOST_SRC_BINDINGS_H_
#define CDRA_HOST_SRC_BINDINGS_H_

#include <nanobind/nanobind.h>

namespace cdra::host {

void BindGeometry(nanobind::module_& m);
void BindCableKinematics(nanobind::module_& m);
void BindTensionClosure(nanobind::module_& m);
void BindTiltTorsion(nanobind::module_& m);
void BindModuleJoints(nanobind::module_& m);
void BindForwardKinematics(nanobind::module_& m);
void BindStatics(nanobind::module_& m);
void BindLie(nanobind::module_& m);
void BindInverseKinematics(nanobind::module_& m);
void BindVelocity(nanobind::module_& m);
void BindPose(nanobind::module_& m);
void BindTensionDistribution(nanobind::module_& m);
void BindPositionCables(nanobind::module_& m);
void BindGravity(nanobind::module_& m);
void BindModuleCalibration(nanobind::module_& m);
void BindArmCalibration(nanobind::module_& m);

}  // namespace cdra::host

#endif  // CDRA_HOST_SRC_BINDINGS_H_
