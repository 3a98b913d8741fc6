#include "control_commands.h"

#include <cstdio>
#include <sstream>

namespace cdra::sim {
namespace {

std::string Error(const std::string& message) {
  return "{\"ok\": false, \"error\": " + JsonString(message) + "}";
}

}  // namespace

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\u%04x", c);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void ControlCommands::Add(const std::string& verb, const std::string& usage,
                          Handler handler) {
  verbs_.push_back({verb, usage, std::move(handler)});
}

std::string ControlCommands::Handle(const std::string& command) const {
  std::istringstream in(command);
  std::string verb;
  std::vector<std::string> args;
  in >> verb;
  for (std::string word; in >> word;) args.push_back(word);
  if (verb == "help") {
    std::string list;
    for (const Verb& v : verbs_) {
      list += (list.empty() ? "" : ", ") + JsonString(v.usage);
    }
    return "{\"ok\": true, \"commands\": [" + list + "]}";
  }
  for (const Verb& v : verbs_) {
    if (v.name != verb) continue;
    std::string fields, error;
    if (!v.handler(args, &fields, &error)) return Error(error);
    return "{\"ok\": true" + (fields.empty() ? "" : ", " + fields) + "}";
  }
  return Error(verb.empty() ? "empty command (try help)"
                            : "unknown command '" + verb + "' (try help)");
}

}  // namespace cdra::sim
