// The runtime control channel of a running cdra-sim (boards/sim/README.md,
// "Runtime control"): a UNIX datagram socket at a path (default
// RUNTIME_DIR/arm.ctl with --arm, RUNTIME_DIR/node-N.ctl otherwise). A
// client sends one command per datagram, ASCII text `VERB ARG...`, from a
// socket bound to an address of its own, and gets one datagram back, a JSON
// object (control_commands.h). Datagrams keep commands whole without any
// framing, the socket file's permissions keep other users out, and a new
// command is one more verb, not a new channel.
#ifndef CDRA_BOARDS_SIM_CONTROL_CHANNEL_H_
#define CDRA_BOARDS_SIM_CONTROL_CHANNEL_H_

#include <functional>
#include <string>

namespace cdra::sim {

class ControlChannel {
 public:
  using Handler = std::function<std::string(const std::string& command)>;

  ControlChannel() = default;
  ControlChannel(const ControlChannel&) = delete;
  ControlChannel& operator=(const ControlChannel&) = delete;
  ~ControlChannel();

  // Binds the socket at `path`, replacing a stale socket file there; false
  // with a message if it cannot (a path too long for a UNIX socket, ...).
  bool Open(const std::string& path, std::string* error);

  // Answers every command waiting, without blocking.
  void Poll(const Handler& handler);

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_CONTROL_CHANNEL_H_
