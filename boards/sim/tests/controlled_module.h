// The firmware's module controller on the sim's plant, for the tests that
// run one module without the rest of the application: a freshly booted
// node's parameters (the EDS defaults, the module and geometry its node id
// selects), the plant of the true (here nominal) geometry, and the control
// step the application runs at 1 kHz (sense, the pose and the stiffness at
// 100 Hz, drive) over the plant steps of each millisecond.
#ifndef CDRA_BOARDS_SIM_TESTS_CONTROLLED_MODULE_H_
#define CDRA_BOARDS_SIM_TESTS_CONTROLLED_MODULE_H_

#include <cstdint>

#include "cdra/app/module_controller.h"
#include "cdra/app/od_binding.h"
#include "cdra/app/parameters.h"
#include "cdra/generated/prototype_arm.h"
#include "module_plant.h"
#include "plant_hal.h"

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

class ControlledModule {
 public:
  // The controller configured with p and engaged in joint mode (it takes up
  // the slack first).
  ControlledModule(int module_index, const app::Parameters& p,
                   const app::SetpointGenerator::Limits& limits = {})
      : plant(generated::PrototypeArm<double>().module[module_index],
              Plant(module_index)),
        encoders(plant),
        sensors(plant),
        motors(plant) {
    controller.Configure(p, limits, encoders);
    controller.Engage(app::Mode::kJointAngles);
  }
  ControlledModule(const ControlledModule&) = delete;
  ControlledModule& operator=(const ControlledModule&) = delete;

  // One millisecond. From kSendAfterMs on, once the slack is taken up, the
  // joint target goes to the controller, once: sent() says whether it has,
  // accepted() whether the controller took it.
  void Step(const core::JointVector<float>& target) {
    const int steps_per_ms = static_cast<int>(1000 / plant.step_us());
    for (int s = 0; s < steps_per_ms; ++s) plant.Step();
    controller.Sense(encoders, sensors, 1e-3f);
    if (ms_ % 10 == 0) {  // the application's housekeeping
      controller.EstimatePose();
      controller.UpdateStiffness();
    }
    if (!sent_ && ms_ >= kSendAfterMs && !controller.taking_up()) {
      int joint = -1;
      accepted_ = controller.SetJointTarget(target, &joint) ==
                  app::SetpointResult::kAccepted;
      sent_ = true;
    }
    controller.Drive(1e-3f, motors);
    ++ms_;
  }
  bool sent() const { return sent_; }
  bool accepted() const { return accepted_; }

  static constexpr int kSendAfterMs = 300;

  ModulePlant plant;
  PlantEncoders encoders;
  PlantTensionSensors sensors;
  PlantMotors motors;
  app::ModuleController controller;

 private:
  static PlantParams Plant(int module_index) {
    PlantParams pp;
    pp.platform = DefaultPlatform(module_index);
    return pp;
  }

  int ms_ = 0;
  bool sent_ = false;
  bool accepted_ = false;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_TESTS_CONTROLLED_MODULE_H_
