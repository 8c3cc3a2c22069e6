#include "walkex/can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "monotonic_clock.hpp"

extern "C" {
#include <libsocketcan.h>
}

namespace walkex::can {

bool socketCanAvailable(std::string* why) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (why) *why = std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW): ") + std::strerror(errno);
    return false;
  }
  close(fd);
  return true;
}

SocketCanTransport::SocketCanTransport(const std::array<std::string, 2>& interfaces)
    : names_(interfaces) {
  std::string why;
  if (!socketCanAvailable(&why)) throw SocketCanUnavailable("SocketCAN unavailable: " + why);
  for (int b = 0; b < 2; ++b) {
    fd_[b] = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (fd_[b] < 0)
      throw std::runtime_error("SocketCAN: socket: " + std::string(std::strerror(errno)));
    can_err_mask_t mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_RESTARTED;
    setsockopt(fd_[b], SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask);
    const int ts = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE |
                   SOF_TIMESTAMPING_RX_HARDWARE | SOF_TIMESTAMPING_RAW_HARDWARE;
    if (setsockopt(fd_[b], SOL_SOCKET, SO_TIMESTAMPING, &ts, sizeof ts) != 0) {
      const int on = 1;
      setsockopt(fd_[b], SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
    }
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, names_[b].c_str(), IFNAMSIZ - 1);
    if (ioctl(fd_[b], SIOCGIFINDEX, &ifr) != 0)
      throw std::runtime_error("SocketCAN: no interface '" + names_[b] +
                               "': " + std::strerror(errno));
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd_[b], reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("SocketCAN: bind " + names_[b] + ": " + std::strerror(errno));
  }
}

SocketCanTransport::~SocketCanTransport() {
  for (int fd : fd_)
    if (fd >= 0) close(fd);
}

double SocketCanTransport::now() const { return monotonicSeconds(); }

bool SocketCanTransport::send(const Frame& f) {
  if (f.bus < 0 || f.bus > 1) return false;
  can_frame cf{};
  cf.can_id = f.extended ? (f.id | CAN_EFF_FLAG) : f.id;
  cf.can_dlc = f.length;
  std::memcpy(cf.data, f.data.data(), f.length);
  return write(fd_[f.bus], &cf, sizeof cf) == static_cast<ssize_t>(sizeof cf);
}

bool SocketCanTransport::receive(Frame& out, double deadline) {
  while (true) {
    for (int b = 0; b < 2; ++b) {
      can_frame cf{};
      char control[256];
      iovec iov{&cf, sizeof cf};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t n = recvmsg(fd_[b], &msg, 0);
      if (n != static_cast<ssize_t>(sizeof cf)) continue;
      if (cf.can_id & CAN_ERR_FLAG) {  // error frame: track the controller's state
        if (cf.can_id & CAN_ERR_BUSOFF)
          state_[b] = BusState::kBusOff;
        else if (cf.can_id & CAN_ERR_RESTARTED)
          state_[b] = BusState::kErrorActive;
        else if ((cf.can_id & CAN_ERR_CRTL) &&
                 (cf.data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)))
          state_[b] = BusState::kErrorPassive;
        continue;
      }
      out = Frame{};
      out.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
      out.id = cf.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      out.length = cf.can_dlc;
      std::memcpy(out.data.data(), cf.data, std::min<int>(cf.can_dlc, 8));
      out.bus = b;
      out.stamp = now();
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPING) {
          const auto* ts = reinterpret_cast<const timespec*>(CMSG_DATA(c));
          const timespec& t = ts[2].tv_sec ? ts[2] : ts[0];  // hardware if there, else software
          out.stamp = static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
        }
      }
      return true;
    }
    const double wait = deadline - now();
    if (wait <= 0) return false;
    pollfd p[2] = {{fd_[0], POLLIN, 0}, {fd_[1], POLLIN, 0}};
    poll(p, 2, static_cast<int>(std::ceil(wait * 1e3)));
  }
}

BusState SocketCanTransport::state(int bus) const {
  int s = 0;
  if (can_get_state(names_[bus].c_str(), &s) == 0) {
    if (s == CAN_STATE_BUS_OFF) return BusState::kBusOff;
    if (s == CAN_STATE_ERROR_PASSIVE) return BusState::kErrorPassive;
    return BusState::kErrorActive;
  }
  return state_[bus];
}

bool SocketCanTransport::restart(int bus) { return can_do_restart(names_[bus].c_str()) == 0; }

}  // namespace walkex::can
