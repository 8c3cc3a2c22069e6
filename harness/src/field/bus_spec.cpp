#include "walkex/harness/bus_spec.hpp"

#include <cctype>
#include <stdexcept>

#include "walkex/can/cannelloni.hpp"
#include "walkex/can/socketcan.hpp"

namespace walkex::harness {
namespace {

std::string nextInterface(const std::string& name) {
  size_t d = name.size();
  while (d > 0 && std::isdigit(static_cast<unsigned char>(name[d - 1]))) --d;
  if (d == name.size())
    throw std::invalid_argument(
        "--bus socketcan:" + name +
        ": expected two interfaces (bus 0, bus 1), e.g. socketcan:can0,can1");
  return name.substr(0, d) + std::to_string(std::stoi(name.substr(d)) + 1);
}

}  // namespace

BusSpec parseBusSpec(const std::string& text) {
  BusSpec s;
  s.text = text;
  const auto bad = [&](const std::string& what) {
    return std::invalid_argument("--bus '" + text + "': " + what +
                                 " (expected udp:ADDR:PORT or socketcan:IF0[,IF1])");
  };
  if (text.rfind("udp:", 0) == 0) {
    s.kind = BusSpec::Kind::kUdp;
    const std::string rest = text.substr(4);
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0) throw bad("missing ADDR or PORT");
    s.address = rest.substr(0, colon);
    const std::string port = rest.substr(colon + 1);
    if (port.empty() || port.find_first_not_of("0123456789") != std::string::npos)
      throw bad("PORT '" + port + "' is not a number");
    s.port = std::stoi(port);
    if (s.port < 1 || s.port > 65532)
      throw bad("PORT must be 1 … 65532 (four ports from it are used)");
    return s;
  }
  if (text.rfind("socketcan:", 0) == 0) {
    s.kind = BusSpec::Kind::kSocketCan;
    const std::string rest = text.substr(10);
    const size_t comma = rest.find(',');
    s.interfaces[0] = rest.substr(0, comma);
    s.interfaces[1] =
        comma == std::string::npos ? nextInterface(s.interfaces[0]) : rest.substr(comma + 1);
    if (s.interfaces[0].empty() || s.interfaces[1].empty()) throw bad("empty interface name");
    return s;
  }
  throw bad("unknown kind");
}

std::unique_ptr<can::Transport> openBus(const BusSpec& spec, BusSide side) {
  if (spec.kind == BusSpec::Kind::kSocketCan)
    return std::make_unique<can::SocketCanTransport>(spec.interfaces);
  const int p = spec.port;
  can::UdpEndpoints e;
  e.address = spec.address;
  if (side == BusSide::kController) {
    e.local_ports = {p, p + 2};
    e.remote_ports = {p + 1, p + 3};
  } else {
    e.local_ports = {p + 1, p + 3};
    e.remote_ports = {p, p + 2};
  }
  return std::make_unique<can::UdpTransport>(e);
}

}  // namespace walkex::harness
