#include "truth_file.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "roster.h"

namespace cdra::sim {
namespace {

// The firmware's dictionary has room for 6 cables per module
// (protocol/README.md).
constexpr int kMaxCables = 6;

struct Section {
  bool found = false;
  std::string joint;
  std::vector<core::Vec3<double>> base, platform;
};

bool Fail(int line, const std::string& what, std::string* error) {
  *error = "truth file line " + std::to_string(line) + ": " + what;
  return false;
}

bool ReadVec3(std::istringstream& in, core::Vec3<double>* v) {
  for (int k = 0; k < 3; ++k) {
    if (!(in >> (*v)(k)) || !std::isfinite((*v)(k))) return false;
  }
  return true;
}

}  // namespace

bool ParseTruth(const std::string& text, const std::string& module,
                core::ModuleGeometry<double>* geometry, std::string* error) {
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  bool have_format = false;
  bool in_module = false;
  Section s;
  while (std::getline(lines, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream in(line);
    std::string key;
    if (!(in >> key)) continue;
    std::string value;
    if (!have_format) {
      if (key != "format" || !(in >> value) || value != kTruthFormat) {
        return Fail(number,
                    std::string("expected 'format ") + kTruthFormat + "'",
                    error);
      }
      have_format = true;
    } else if (key == "module") {
      if (!(in >> value) || ModuleIndexByName(value) < 0) {
        return Fail(number, "expected 'module " + ModuleNames("|", "|") + "'",
                    error);
      }
      in_module = value == module;
      if (in_module && s.found)
        return Fail(number, "module " + value + " twice", error);
      s.found = s.found || in_module;
    } else if (key == "joint") {
      if (!(in >> value) || (value != "spherical" && value != "revolute")) {
        return Fail(number, "expected 'joint spherical|revolute'", error);
      }
      if (in_module) s.joint = value;
    } else if (key == "cable") {
      core::Vec3<double> b, p;
      if (!ReadVec3(in, &b) || !ReadVec3(in, &p)) {
        return Fail(number, "expected 'cable BX BY BZ PX PY PZ' (mm)", error);
      }
      if (in_module) {
        s.base.push_back(b);
        s.platform.push_back(p);
      }
    } else {
      return Fail(number, "unknown record '" + key + "'", error);
    }
    if (in >> value) return Fail(number, "unexpected '" + value + "'", error);
  }
  if (!have_format) return Fail(number, "empty", error);
  if (!s.found) {
    *error = "truth file: no module " + module;
    return false;
  }
  if (s.joint.empty()) {
    *error = "truth file: module " + module + " has no joint";
    return false;
  }
  const bool revolute = s.joint == "revolute";
  const int cables = static_cast<int>(s.base.size());
  const int dof = revolute ? 1 : 3;
  if (cables < dof + 1 || cables > kMaxCables) {
    *error = "truth file: module " + module + " needs " +
             std::to_string(dof + 1) + " to " + std::to_string(kMaxCables) +
             " cables, has " + std::to_string(cables);
    return false;
  }
  core::ModuleGeometry<double> g;
  g.type = revolute ? core::JointType::kRevolute : core::JointType::kSpherical;
  g.base.resize(3, cables);
  g.platform.resize(3, cables);
  for (int i = 0; i < cables; ++i) {
    g.base.col(i) = s.base[i];
    g.platform.col(i) = s.platform[i];
    if ((s.base[i] - s.platform[i]).norm() < 1e-6) {
      *error = "truth file: module " + module + " cable " +
               std::to_string(i + 1) + " has zero length at home";
      return false;
    }
  }
  *geometry = g;
  return true;
}

bool ReadTruthFile(const std::string& path, const std::string& module,
                   core::ModuleGeometry<double>* geometry, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read truth file " + path;
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  if (!ParseTruth(text.str(), module, geometry, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace cdra::sim
