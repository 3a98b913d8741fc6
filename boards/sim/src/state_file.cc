#include "state_file.h"

#include <cstdio>
#include <functional>

namespace cdra::sim {
namespace {

std::string List(int n, const std::function<double(int)>& value) {
  std::string out = "[";
  char number[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(number, sizeof(number), "%s%.9g", i ? ", " : "", value(i));
    out += number;
  }
  return out + "]";
}

std::string ArmJson(const ArmPlant& arm) {
  const core::RigidTransform<double> t = arm.ToolPose();
  char payload[64];
  std::snprintf(payload, sizeof(payload), ", \"payload_kg\": %.9g",
                arm.payload_kg());
  std::string rows;
  for (int r = 0; r < 3; ++r) {
    rows += (r ? ", " : "") + List(3, [&](int c) { return t.R(r, c); });
  }
  return payload + std::string(", \"tool_pose\": {\"position_mm\": ") +
         List(3, [&](int i) { return t.p(i); }) + ", \"rotation\": [" + rows +
         "]}";
}

}  // namespace

std::string StateJson(int node_id, const std::string& module,
                      const ModulePlant& plant, const ArmPlant* arm) {
  const core::JointVector<double> q = plant.joints();
  const int m = plant.cables();
  char head[96];
  std::snprintf(head, sizeof(head),
                "{\"node_id\": %d, \"module\": \"%s\", \"time_s\": %.6f",
                node_id, module.c_str(),
                static_cast<double>(plant.time_us()) * 1e-6);
  return std::string(head) + ", \"joints_rad\": " +
         List(static_cast<int>(q.size()), [&](int i) { return q(i); }) +
         ", \"lengths_mm\": " +
         List(m, [&](int i) { return plant.length_mm(i); }) +
         ", \"free_lengths_mm\": " +
         List(m, [&](int i) { return plant.free_length_mm(i); }) +
         ", \"tensions_n\": " +
         List(m, [&](int i) { return plant.tension(i); }) +
         ", \"torques_nm\": " +
         List(m, [&](int i) { return plant.torque(i); }) +
         ", \"applied_torques_nm\": " +
         List(m, [&](int i) { return plant.applied_torque(i); }) +
         ", \"gravity_moment_nm\": " +
         List(3, [&](int i) { return plant.gravity_moment()(i); }) +
         (arm ? ArmJson(*arm) : std::string()) + "}\n";
}

bool WriteStateFile(const std::string& path, const std::string& json) {
  const std::string partial = path + ".partial";
  std::FILE* f = std::fopen(partial.c_str(), "w");
  if (f == nullptr) return false;
  const bool written =
      std::fwrite(json.data(), 1, json.size(), f) == json.size();
  if (std::fclose(f) != 0 || !written) return false;
  return std::rename(partial.c_str(), path.c_str()) == 0;
}

}  // namespace cdra::sim
