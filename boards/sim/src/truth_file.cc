#include "truth_file.h"

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "roster.h"

namespace cdra::sim {
namespace {

// The firmware's dictionary has room for 6 cables per module
// (protocol/README.md).
constexpr int kMaxCables = 6;

struct Section {
  std::string joint;
  std::vector<core::Vec3<double>> base, platform;
  std::vector<double> limits;  // LO HI pairs
  std::optional<core::LinkMass<double>> mass;
};

struct Truth {
  std::map<std::string, Section> modules;
  std::optional<Eigen::Vector3d> gravity;
};

bool Fail(int line, const std::string& what, std::string* error) {
  *error = "truth file line " + std::to_string(line) + ": " + what;
  return false;
}

bool ReadNumbers(std::istringstream& in, int n, double* out) {
  for (int k = 0; k < n; ++k) {
    if (!(in >> out[k]) || !std::isfinite(out[k])) return false;
  }
  return true;
}

bool ReadVec3(std::istringstream& in, core::Vec3<double>* v) {
  return ReadNumbers(in, 3, v->data());
}

// One record of a module section (`joint`, `cable`, `limits`, `mass`).
bool ParseModuleRecord(const std::string& key, std::istringstream& in,
                       int number, Section* s, std::string* error) {
  std::string value;
  if (key == "joint") {
    if (!(in >> value) || (value != "spherical" && value != "revolute")) {
      return Fail(number, "expected 'joint spherical|revolute'", error);
    }
    s->joint = value;
  } else if (key == "cable") {
    core::Vec3<double> b, p;
    if (!ReadVec3(in, &b) || !ReadVec3(in, &p)) {
      return Fail(number, "expected 'cable BX BY BZ PX PY PZ' (mm)", error);
    }
    s->base.push_back(b);
    s->platform.push_back(p);
  } else if (key == "limits") {
    double x;
    bool finite = true;
    s->limits.clear();
    while (in >> x) {
      finite = finite && std::isfinite(x);
      s->limits.push_back(x);
    }
    in.clear();
    const size_t n = s->limits.size();
    if (!finite || (n != 2 && n != 6)) {
      return Fail(number, "expected 'limits LO HI [LO HI LO HI]' (rad)", error);
    }
    for (size_t k = 0; k < n; k += 2) {
      if (!(s->limits[k] <= s->limits[k + 1])) {
        return Fail(number, "limits: LO above HI", error);
      }
    }
  } else if (key == "mass") {
    core::LinkMass<double> m;
    if (!ReadNumbers(in, 1, &m.kg) || m.kg < 0.0 || !ReadVec3(in, &m.com)) {
      return Fail(number, "expected 'mass KG CX CY CZ' (kg >= 0, mm)", error);
    }
    s->mass = m;
  } else {
    return Fail(number, "unknown record '" + key + "'", error);
  }
  return true;
}

bool Parse(const std::string& text, Truth* truth, std::string* error) {
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  bool have_format = false;
  Section* section = nullptr;
  while (std::getline(lines, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream in(line);
    std::string key;
    if (!(in >> key)) continue;
    std::string value;
    if (!have_format) {
      if (key != "format" || !(in >> value) ||
          (value != kTruthFormat && value != kTruthFormat1)) {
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
      if (truth->modules.count(value)) {
        return Fail(number, "module " + value + " twice", error);
      }
      section = &truth->modules[value];
    } else if (key == "gravity") {
      Eigen::Vector3d g;
      if (!ReadVec3(in, &g)) {
        return Fail(number, "expected 'gravity GX GY GZ' (m/s^2)", error);
      }
      truth->gravity = g;
    } else {
      Section ignored;  // records before any module section
      if (!ParseModuleRecord(key, in, number, section ? section : &ignored,
                             error)) {
        return false;
      }
    }
    if (in >> value) return Fail(number, "unexpected '" + value + "'", error);
  }
  if (!have_format) return Fail(number, "empty", error);
  return true;
}

bool ReadText(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read truth file " + path;
    return false;
  }
  std::stringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

}  // namespace

bool ParseTruth(const std::string& text, const std::string& module,
                core::ModuleGeometry<double>* geometry, std::string* error) {
  Truth truth;
  if (!Parse(text, &truth, error)) return false;
  const auto found = truth.modules.find(module);
  if (found == truth.modules.end()) {
    *error = "truth file: no module " + module;
    return false;
  }
  const Section& s = found->second;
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
  if (!s.limits.empty() && static_cast<int>(s.limits.size()) != 2 * dof) {
    *error = "truth file: module " + module + " needs " +
             std::to_string(2 * dof) + " numbers of limits, has " +
             std::to_string(s.limits.size());
    return false;
  }
  core::ModuleGeometry<double> g;
  g.type = revolute ? core::JointType::kRevolute : core::JointType::kSpherical;
  g.limits = geometry->limits;
  for (int k = 0; k < static_cast<int>(s.limits.size()) / 2; ++k) {
    g.limits.lower(k) = s.limits[2 * k];
    g.limits.upper(k) = s.limits[2 * k + 1];
  }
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

bool ParseTruthMasses(const std::string& text, core::ArmGeometry<double>* arm,
                      std::string* error) {
  Truth truth;
  if (!Parse(text, &truth, error)) return false;
  if (truth.gravity) arm->gravity = *truth.gravity;
  for (const auto& [name, s] : truth.modules) {
    if (s.mass) arm->link[ModuleIndexByName(name)] = *s.mass;
  }
  return true;
}

bool ReadTruthFile(const std::string& path, const std::string& module,
                   core::ModuleGeometry<double>* geometry, std::string* error) {
  std::string text;
  if (!ReadText(path, &text, error)) return false;
  if (!ParseTruth(text, module, geometry, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

bool ReadTruthMasses(const std::string& path, core::ArmGeometry<double>* arm,
                     std::string* error) {
  std::string text;
  if (!ReadText(path, &text, error)) return false;
  if (!ParseTruthMasses(text, arm, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace cdra::sim
