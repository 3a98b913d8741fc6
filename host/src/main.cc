// cdra._core: the C++ kinematics and statics core, in double, for Python.
#include <nanobind/nanobind.h>

#include "bindings.h"

NB_MODULE(_core, m) {
  m.doc() =
      "Bindings of the cdra C++ core (firmware/core/include/cdra/core), "
      "instantiated in double. Units mm and rad. Use the cdra package's "
      "Pythonic wrappers (cdra.Arm) rather than this module directly.";
  cdra::host::BindGeometry(m);
  cdra::host::BindCableKinematics(m);
  cdra::host::BindTensionClosure(m);
  cdra::host::BindTiltTorsion(m);
  cdra::host::BindModuleJoints(m);
  cdra::host::BindForwardKinematics(m);
  cdra::host::BindStatics(m);
  cdra::host::BindLie(m);
  cdra::host::BindInverseKinematics(m);
  cdra::host::BindVelocity(m);
  cdra::host::BindPose(m);
  cdra::host::BindTensionDistribution(m);
  cdra::host::BindPositionCables(m);
  cdra::host::BindGravity(m);
  cdra::host::BindModuleCalibration(m);
  cdra::host::BindArmCalibration(m);
}
