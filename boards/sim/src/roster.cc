#include "roster.h"

#include "cdra/generated/roster.h"

namespace cdra::sim {

using generated::kRoster;
using generated::kRosterSize;

int ModuleIndexByName(const std::string& name) {
  for (int i = 0; i < kRosterSize; ++i) {
    if (name == kRoster[i].name) return i;
  }
  return -1;
}

int ModuleIndexByNodeId(int node_id) {
  for (int i = 0; i < kRosterSize; ++i) {
    if (node_id == kRoster[i].node_id) return i;
  }
  return -1;
}

std::string ModuleNames(const char* separator, const char* last) {
  std::string out;
  for (int i = 0; i < kRosterSize; ++i) {
    if (i > 0) out += i + 1 < kRosterSize ? separator : last;
    out += kRoster[i].name;
  }
  return out;
}

std::string DefaultNodeIds() {
  std::string out;
  for (int i = 0; i < kRosterSize; ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(kRoster[i].node_id);
  }
  return out;
}

}  // namespace cdra::sim
