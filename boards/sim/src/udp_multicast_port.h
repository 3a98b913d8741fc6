// The CAN port on python-can's `udp_multicast` virtual bus: every frame a
// datagram (can_datagram.h) to an IPv4 multicast group, so that the sims
// and any python-can client (`can.Bus(interface="udp_multicast",
// channel="239.74.163.2")`) share one bus, on hosts whose kernel has no
// CAN, and on macOS or Windows.
//
// The sockets are set up as python-can sets up its own (bus.py): TTL 1,
// SO_REUSEADDR and SO_REUSEPORT on the group's port, the group joined on
// the default interface, multicast loopback on so that every process on the
// host hears every other. python-can hears its own datagrams too (it does
// not filter them); a CAN controller does not, so the sim sends from a
// second socket and drops what arrives from that socket's address.
//
// Where the multicast route leaves by a real interface, the bus must only
// run inside a private network namespace whose only interface is loopback:
// docs/virtual-can.md and boards/sim/README.md.
#ifndef CDRA_BOARDS_SIM_UDP_MULTICAST_PORT_H_
#define CDRA_BOARDS_SIM_UDP_MULTICAST_PORT_H_

#include <netinet/in.h>

#include <cstdint>
#include <string>

#include "bus_port.h"

namespace cdra::sim {

struct UdpMulticastOptions {
  // UdpMulticastBus.DEFAULT_GROUP_IPv4 and the default port of python-can.
  std::string group = "239.74.163.2";
  uint16_t port = 43113;
  // Room for bursts (an unpaced burst of 2000 frames lost 15 % with default
  // buffers: docs/virtual-can.md, "Loss on udp_multicast"); the kernel caps
  // it at net.core.rmem_max.
  int receive_buffer_bytes = 1 << 20;
};

class UdpMulticastPort : public BusPort {
 public:
  UdpMulticastPort() = default;
  ~UdpMulticastPort() override;
  UdpMulticastPort(const UdpMulticastPort&) = delete;
  UdpMulticastPort& operator=(const UdpMulticastPort&) = delete;

  bool Open(const UdpMulticastOptions& options, std::string* error);

  bool Send(const hal::CanFrame& frame) override;
  int fd() const override { return rx_fd_; }
  void Pump() override;

 private:
  int rx_fd_ = -1;
  int tx_fd_ = -1;
  sockaddr_in own_ = {};  // where our datagrams come from
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_UDP_MULTICAST_PORT_H_
