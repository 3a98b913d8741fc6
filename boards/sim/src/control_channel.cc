#include "control_channel.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cdra::sim {
namespace {

// A command is a short line of text; longer datagrams are cut and refused.
constexpr size_t kMaxCommand = 512;

}  // namespace

ControlChannel::~ControlChannel() {
  if (fd_ < 0) return;
  close(fd_);
  unlink(path_.c_str());
}

bool ControlChannel::Open(const std::string& path, std::string* error) {
  sockaddr_un addr = {};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    *error = "control socket path '" + path + "' must be 1 to " +
             std::to_string(sizeof(addr.sun_path) - 1) + " characters";
    return false;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    *error = std::string("control socket: ") + std::strerror(errno);
    return false;
  }
  struct stat st;
  if (lstat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) {
    unlink(path.c_str());  // a stale one, left by a killed sim
  }
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    *error =
        "cannot bind the control socket " + path + ": " + std::strerror(errno);
    close(fd_);
    fd_ = -1;
    return false;
  }
  chmod(path.c_str(), 0600);
  path_ = path;
  return true;
}

void ControlChannel::Poll(const Handler& handler) {
  if (fd_ < 0) return;
  char buffer[kMaxCommand + 1];
  for (;;) {
    sockaddr_un from = {};
    socklen_t from_len = sizeof(from);
    const ssize_t n = recvfrom(fd_, buffer, sizeof(buffer), 0,
                               reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) return;  // EAGAIN: nothing more waiting
    const std::string reply =
        static_cast<size_t>(n) > kMaxCommand
            ? std::string("{\"ok\": false, \"error\": \"command too long\"}")
            : handler(std::string(buffer, static_cast<size_t>(n)));
    // An unbound sender has no address to answer to: it gets nothing.
    if (from_len > sizeof(sa_family_t)) {
      sendto(fd_, reply.data(), reply.size(), MSG_DONTWAIT,
             reinterpret_cast<const sockaddr*>(&from), from_len);
    }
  }
}

}  // namespace cdra::sim
