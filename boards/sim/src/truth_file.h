// The TRUE geometry of the simulated modules (--truth): what the plant is
// built from, while the firmware keeps its own nominal parameters, so that
// a calibration (thesis chapter 6) has errors to find.
//
// A plain text file (boards/sim/README.md, "Truth files"), one record a
// line, `#` starting a comment:
//   format cdra-sim-truth/1
//   module shoulder            (shoulder, elbow or wrist; starts a section)
//   joint spherical            (spherical or revolute)
//   cable BX BY BZ PX PY PZ    (mm: base point in the module's base frame,
//                               platform point in its platform frame, both
//                               relative to the joint centre; one line per
//                               cable, in cable order)
//   limits LO HI [LO HI LO HI] (rad, optional: the joint limits, where the
//                               plant's joint stops are: alpha, or phi,
//                               theta, sigma)
//   mass KG CX CY CZ           (optional: the link's mass and centre of
//                               mass, mm in the platform frame)
//   gravity GX GY GZ           (optional, anywhere: m/s^2 in {O})
// Format 2 added the last three records; format 1 files are still read.
// boards/sim/arm_to_truth.py writes one from an arm file (docs: the loader
// arm/arm_file.py).
#ifndef CDRA_BOARDS_SIM_TRUTH_FILE_H_
#define CDRA_BOARDS_SIM_TRUTH_FILE_H_

#include <string>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/module.h"

namespace cdra::sim {

inline constexpr const char* kTruthFormat = "cdra-sim-truth/2";
inline constexpr const char* kTruthFormat1 = "cdra-sim-truth/1";

// Reads the section `module` of the truth file text; false with a message
// naming the line if the text is malformed or has no such module. Without a
// limits record the geometry keeps the limits it had on entry (the nominal
// arm's, from the caller).
bool ParseTruth(const std::string& text, const std::string& module,
                core::ModuleGeometry<double>* geometry, std::string* error);

// The links' masses and the gravity of the file, each over what `arm` held
// on entry (the nominal arm's) where the file gives one.
bool ParseTruthMasses(const std::string& text, core::ArmGeometry<double>* arm,
                      std::string* error);

bool ReadTruthFile(const std::string& path, const std::string& module,
                   core::ModuleGeometry<double>* geometry, std::string* error);
bool ReadTruthMasses(const std::string& path, core::ArmGeometry<double>* arm,
                     std::string* error);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_TRUTH_FILE_H_
