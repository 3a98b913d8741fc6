// The arm's modules as the sim names them: lookups in the module roster
// (arm/roster.yaml, generated as cdra/generated/roster.h), so that the
// command line and the truth file accept exactly the roster's modules.
#ifndef CDRA_BOARDS_SIM_ROSTER_H_
#define CDRA_BOARDS_SIM_ROSTER_H_

#include <string>

namespace cdra::sim {

// The roster index (core::ModuleIndex) of the module called `name`, or -1.
int ModuleIndexByName(const std::string& name);

// The roster index of the module whose default node id is `node_id`, or -1.
int ModuleIndexByNodeId(int node_id);

// The roster's module names for messages, e.g. "shoulder, elbow or wrist"
// (separator ", ", last " or ").
std::string ModuleNames(const char* separator, const char* last);

// The roster's default node ids for messages, e.g. "1, 2, 3".
std::string DefaultNodeIds();

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_ROSTER_H_
