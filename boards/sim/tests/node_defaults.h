// The parameters of a freshly booted node of the default arm, for the tests
// that run the firmware's module controller on the sim's plant: the EDS
// defaults with the module and geometry the node id selects.
#ifndef CDRA_BOARDS_SIM_TESTS_NODE_DEFAULTS_H_
#define CDRA_BOARDS_SIM_TESTS_NODE_DEFAULTS_H_

#include <cstdint>

#include "cdra/app/od_binding.h"
#include "cdra/app/parameters.h"

namespace cdra::sim {

// module_index: core::ModuleIndex (node id - 1).
inline app::Parameters NodeDefaults(int module_index) {
  app::od::Storage v = app::od::kDefaults;
  app::ModuleParams module{};
  app::GeometryParams geometry{};
  app::DefaultModule(static_cast<uint8_t>(module_index + 1), &module,
                     &geometry);
  app::WriteModule(module, geometry, &v);
  return app::ReadParameters(v);
}

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_TESTS_NODE_DEFAULTS_H_
