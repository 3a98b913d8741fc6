#include "control_verbs.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace cdra::sim {
namespace {

std::string PayloadField(const ArmPlant& arm) {
  char text[48];
  std::snprintf(text, sizeof(text), "\"payload_kg\": %.9g", arm.payload_kg());
  return text;
}

}  // namespace

void AddArmCommands(ControlCommands* commands, ArmPlant* arm) {
  commands->Add("payload", "payload KG",
                [arm](const std::vector<std::string>& args, std::string* fields,
                      std::string* error) {
                  char* end = nullptr;
                  errno = 0;
                  const double kg = args.size() == 1
                                        ? std::strtod(args[0].c_str(), &end)
                                        : NAN;
                  if (args.size() != 1 || *end != '\0' || errno != 0 ||
                      !std::isfinite(kg) || kg < 0.0) {
                    *error = "payload takes one mass in kg, >= 0";
                    return false;
                  }
                  arm->set_payload_kg(kg);
                  *fields = PayloadField(*arm);
                  return true;
                });
}

void AddStatusCommand(ControlCommands* commands,
                      std::function<uint64_t()> now_us, const ArmPlant* arm) {
  commands->Add("status", "status",
                [now_us = std::move(now_us), arm](
                    const std::vector<std::string>& args, std::string* fields,
                    std::string* error) {
                  if (!args.empty()) {
                    *error = "status takes no arguments";
                    return false;
                  }
                  char text[48];
                  std::snprintf(text, sizeof(text), "\"time_s\": %.6f",
                                static_cast<double>(now_us()) * 1e-6);
                  *fields = text;
                  if (arm) *fields += ", " + PayloadField(*arm);
                  return true;
                });
}

}  // namespace cdra::sim
