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
// boards/sim/arm_to_truth.py writes one from an arm file (docs: the loader
// arm/arm_file.py).
#ifndef CDRA_BOARDS_SIM_TRUTH_FILE_H_
#define CDRA_BOARDS_SIM_TRUTH_FILE_H_

#include <string>

#include "cdra/core/module.h"

namespace cdra::sim {

inline constexpr const char* kTruthFormat = "cdra-sim-truth/1";

// Reads the section `module` of the truth file text; false with a message
// naming the line if the text is malformed or has no such module.
bool ParseTruth(const std::string& text, const std::string& module,
                core::ModuleGeometry<double>* geometry, std::string* error);

bool ReadTruthFile(const std::string& path, const std::string& module,
                   core::ModuleGeometry<double>* geometry, std::string* error);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_TRUTH_FILE_H_
