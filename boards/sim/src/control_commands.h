// The verbs of the runtime control channel (control_channel.h): each
// command is `VERB ARG...` (words separated by blanks), each reply one JSON
// object, `{"ok": true, ...fields}` or `{"ok": false, "error": "..."}`.
// `help` lists the verbs with their arguments. The sim registers its verbs at
// start (main.cc: `payload KG` and `status` with --arm); a later fault test
// (cutting a cable, a bump) is one more Add.
#ifndef CDRA_BOARDS_SIM_CONTROL_COMMANDS_H_
#define CDRA_BOARDS_SIM_CONTROL_COMMANDS_H_

#include <functional>
#include <string>
#include <vector>

namespace cdra::sim {

class ControlCommands {
 public:
  // From the words after the verb: true with the reply's fields (JSON
  // members without braces, e.g. `"payload_kg": 2`, or empty), or false with
  // a message.
  using Handler = std::function<bool(const std::vector<std::string>& args,
                                     std::string* fields, std::string* error)>;

  // `usage`: the verb and its arguments, as `help` lists them.
  void Add(const std::string& verb, const std::string& usage, Handler handler);

  // The reply to one command.
  std::string Handle(const std::string& command) const;

 private:
  struct Verb {
    std::string name, usage;
    Handler handler;
  };
  std::vector<Verb> verbs_;
};

// `s` as a JSON string literal.
std::string JsonString(const std::string& s);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_CONTROL_COMMANDS_H_
