#include "walkex/can/cannelloni.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "monotonic_clock.hpp"

namespace walkex::can {
namespace {
constexpr std::uint32_t kEffFlag = 0x80000000u;
}

namespace {
/// One frame's bytes after the header: the can_id (big-endian, EFF flag), the length, the data.
std::size_t putFrame(const Frame& f, std::uint8_t* out) {
  const std::uint32_t id = f.extended ? (f.id | kEffFlag) : f.id;
  std::size_t p = 0;
  for (int s = 24; s >= 0; s -= 8) out[p++] = static_cast<std::uint8_t>(id >> s);
  out[p++] = f.length;
  for (int i = 0; i < f.length; ++i) out[p++] = f.data[i];
  return p;
}
void putHeader(std::size_t count, std::uint8_t sequence, std::uint8_t* out) {
  out[0] = kCannelloniVersion;
  out[1] = kCannelloniData;
  out[2] = sequence;
  out[3] = static_cast<std::uint8_t>(count >> 8);
  out[4] = static_cast<std::uint8_t>(count & 0xFF);
}
}  // namespace

std::vector<std::uint8_t> encodeCannelloni(const std::vector<Frame>& frames,
                                           std::uint8_t sequence) {
  std::vector<std::uint8_t> out(5 + frames.size() * kCannelloniMaxFrameBytes);
  putHeader(frames.size(), sequence, out.data());
  std::size_t p = 5;
  for (const Frame& f : frames) p += putFrame(f, out.data() + p);
  out.resize(p);
  return out;
}

bool decodeCannelloni(const std::uint8_t* d, std::size_t n, int bus, std::vector<Frame>& frames,
                      std::uint8_t* sequence) {
  frames.clear();
  if (n < 5 || d[0] != kCannelloniVersion || d[1] != kCannelloniData) return false;
  if (sequence) *sequence = d[2];
  const std::size_t count = (static_cast<std::size_t>(d[3]) << 8) | d[4];
  std::size_t p = 5;
  for (std::size_t k = 0; k < count; ++k) {
    if (p + 5 > n) return false;
    const std::uint32_t id = (std::uint32_t{d[p]} << 24) | (std::uint32_t{d[p + 1]} << 16) |
                             (std::uint32_t{d[p + 2]} << 8) | d[p + 3];
    const std::uint8_t len = d[p + 4];
    p += 5;
    if (len & 0x80) return false;  // CAN FD: not on this machine's classic buses
    if (len > 8 || p + len > n) return false;
    Frame f;
    f.extended = (id & kEffFlag) != 0;
    f.id = id & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.length = len;
    std::memcpy(f.data.data(), d + p, len);
    f.bus = bus;
    p += len;
    frames.push_back(f);
  }
  return p == n;
}

UdpTransport::UdpTransport(const UdpEndpoints& e) {
  decoded_.reserve(64);
  pending_.reserve(256);
  for (int b = 0; b < 2; ++b) {
    fd_[b] = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    if (fd_[b] < 0)
      throw std::runtime_error(std::string("UdpTransport: socket: ") + std::strerror(errno));
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(static_cast<std::uint16_t>(e.local_ports[b]));
    if (inet_pton(AF_INET, e.address.c_str(), &local.sin_addr) != 1)
      throw std::invalid_argument("UdpTransport: '" + e.address + "' is not an IPv4 address");
    if (bind(fd_[b], reinterpret_cast<sockaddr*>(&local), sizeof local) != 0)
      throw std::runtime_error("UdpTransport: bind " + e.address + ":" +
                               std::to_string(e.local_ports[b]) + ": " + std::strerror(errno));
    sockaddr_in peer = local;
    peer.sin_port = htons(static_cast<std::uint16_t>(e.remote_ports[b]));
    peer_[b].resize(sizeof peer);
    std::memcpy(peer_[b].data(), &peer, sizeof peer);
  }
}

UdpTransport::~UdpTransport() {
  for (int fd : fd_)
    if (fd >= 0) close(fd);
}

double UdpTransport::now() const { return monotonicSeconds(); }

bool UdpTransport::send(const Frame& frame) {
  if (frame.bus < 0 || frame.bus > 1) return false;
  // One datagram per frame, built on the stack: nothing allocated per frame.
  std::uint8_t bytes[5 + kCannelloniMaxFrameBytes];
  putHeader(1, tx_seq_[frame.bus]++, bytes);
  const std::size_t n = 5 + putFrame(frame, bytes + 5);
  return sendto(fd_[frame.bus], bytes, n, 0,
                reinterpret_cast<const sockaddr*>(peer_[frame.bus].data()),
                static_cast<socklen_t>(peer_[frame.bus].size())) == static_cast<ssize_t>(n);
}

bool UdpTransport::receive(Frame& out, double deadline) {
  std::uint8_t buf[1500];
  while (true) {
    if (pending_head_ < pending_.size()) {
      out = pending_[pending_head_++];
      return true;
    }
    pending_.clear();  // keeps its capacity: after the first busy ticks nothing is allocated here
    pending_head_ = 0;
    for (int b = 0; b < 2; ++b) {
      const ssize_t n = recv(fd_[b], buf, sizeof buf, 0);
      if (n <= 0) continue;
      std::uint8_t seq = 0;
      if (!decodeCannelloni(buf, static_cast<std::size_t>(n), b, decoded_, &seq)) continue;
      if (rx_started_[b] && seq != static_cast<std::uint8_t>(rx_seq_[b] + 1)) ++gaps_[b];
      rx_started_[b] = true;
      rx_seq_[b] = seq;
      const double t = now();
      for (Frame& f : decoded_) {
        f.stamp = t;
        pending_.push_back(f);
      }
    }
    if (!pending_.empty()) continue;
    const double wait = deadline - now();
    if (wait <= 0) return false;
    pollfd p[2] = {{fd_[0], POLLIN, 0}, {fd_[1], POLLIN, 0}};
    poll(p, 2, static_cast<int>(std::ceil(wait * 1e3)));
  }
}

}  // namespace walkex::can
