// The sim's own verbs on the runtime control channel (control_commands.h):
//   payload KG   (--arm) the point mass at the tool tip from now on; the
//                reply gives "payload_kg"
//   status       the virtual time "time_s" (and with --arm "payload_kg")
#ifndef CDRA_BOARDS_SIM_CONTROL_VERBS_H_
#define CDRA_BOARDS_SIM_CONTROL_VERBS_H_

#include <cstdint>
#include <functional>

#include "arm_plant.h"
#include "control_commands.h"

namespace cdra::sim {

// The payload verb; `arm` outlives the commands.
void AddArmCommands(ControlCommands* commands, ArmPlant* arm);

// The status verb; `arm` may be null (a module alone).
void AddStatusCommand(ControlCommands* commands,
                      std::function<uint64_t()> now_us, const ArmPlant* arm);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_CONTROL_VERBS_H_
