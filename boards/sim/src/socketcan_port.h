// The CAN port on Linux SocketCAN: a raw CAN socket (CAN_RAW) bound to a
// named interface (vcan0, can0, ...). Classic frames only; error frames
// are not subscribed to. The kernel does not echo our own frames back to
// this socket (CAN_RAW_RECV_OWN_MSGS off) but does pass them to every
// other socket on the host (loopback on, its default), as a real bus would.
// Where the kernel has no AF_CAN (some CI containers: docs/virtual-can.md),
// Open fails with an error that says so.
#ifndef CDRA_BOARDS_SIM_SOCKETCAN_PORT_H_
#define CDRA_BOARDS_SIM_SOCKETCAN_PORT_H_

#include <string>

#include "bus_port.h"

namespace cdra::sim {

class SocketCanPort : public BusPort {
 public:
  SocketCanPort() = default;
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  bool Open(const std::string& interface_name, std::string* error);

  bool Send(const hal::CanFrame& frame) override;
  int fd() const override { return fd_; }
  void Pump() override;

 private:
  int fd_ = -1;
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_SOCKETCAN_PORT_H_
