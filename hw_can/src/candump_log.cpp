#include "walkex/can/candump_log.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace walkex::can {

std::string candumpLine(const Frame& f, const std::string& prefix, double epoch_offset) {
  char head[80];
  std::snprintf(head, sizeof head, "(%.6f) %s%d %0*X#", f.stamp + epoch_offset, prefix.c_str(),
                f.bus, f.extended ? 8 : 3, f.id);
  std::string s = head;
  static const char* hex = "0123456789ABCDEF";
  for (int i = 0; i < f.length; ++i) {
    s += hex[f.data[i] >> 4];
    s += hex[f.data[i] & 0xF];
  }
  return s;
}

double epochOffset(double clock_now) {
  const auto wall = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(wall).count() - clock_now;
}

namespace {

bool isHex(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

constexpr std::uint32_t kErrorFlag = 0x20000000u;  // linux/can.h CAN_ERR_FLAG
constexpr int kMaxBus = 255;

}  // namespace

bool parseCandumpLine(const std::string& line, Frame& out, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  // "(stamp) iface ID#DATA": the stamp a finite time ≥ 0, as candump writes it.
  if (line.size() < 2 || line[0] != '(') return fail("expected '(stamp) iface ID#DATA'");
  const size_t close = line.find(')');
  if (close == std::string::npos) return fail("expected '(stamp) iface ID#DATA'");
  const std::string stamp_text = line.substr(1, close - 1);
  char* end = nullptr;
  const double stamp = std::strtod(stamp_text.c_str(), &end);
  if (stamp_text.empty() || *end != '\0' || !std::isfinite(stamp) || stamp < 0.0 ||
      !std::isdigit(static_cast<unsigned char>(stamp_text[0])))
    return fail("timestamp: expected seconds ≥ 0, got '" + stamp_text + "'");
  char iface[32];
  char rest[160];
  char extra[2];
  if (std::sscanf(line.c_str() + close + 1, " %31s %159s %1s", iface, rest, extra) != 2)
    return fail("expected '(stamp) iface ID#DATA'");
  const std::string r = rest;
  const auto hash = r.find('#');
  if (hash != 3 && hash != 8) return fail("expected a 3- or 8-digit hex id before '#'");
  const std::string id_text = r.substr(0, hash);
  if (!isHex(id_text)) return fail("id: expected hex digits, got '" + id_text + "'");
  const unsigned long id = std::strtoul(id_text.c_str(), nullptr, 16);
  Frame f;
  f.extended = hash == 8;
  f.error = f.extended && (id & kErrorFlag) != 0;
  if (f.error ? id > (kErrorFlag | 0x1FFFFFFFu) : id > (f.extended ? 0x1FFFFFFFul : 0x7FFul))
    return fail("id: " + id_text + " is beyond " + (f.extended ? "29" : "11") + " bits");
  f.id = static_cast<std::uint32_t>(f.error ? id & ~kErrorFlag : id);
  std::string data = r.substr(hash + 1);
  if (!data.empty() && data[0] == '#') return fail("a CAN FD frame (ID##…): not on these buses");
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {  // remote request, optional DLC
    f.remote = true;
    const std::string dlc = data.substr(1);
    if (dlc.size() > 1 || (dlc.size() == 1 && (dlc[0] < '0' || dlc[0] > '8')))
      return fail("remote frame: expected R or R0–R8, got '" + data + "'");
    f.length = static_cast<std::uint8_t>(dlc.empty() ? 0 : dlc[0] - '0');
  } else {
    if (data.size() % 2 != 0 || data.size() > 16 || (!data.empty() && !isHex(data)))
      return fail("expected 0–8 data bytes as hex pairs, got '" + data + "'");
    f.length = static_cast<std::uint8_t>(data.size() / 2);
    for (int i = 0; i < f.length; ++i)
      f.data[static_cast<size_t>(i)] = static_cast<std::uint8_t>(
          std::strtoul(data.substr(2 * static_cast<size_t>(i), 2).c_str(), nullptr, 16));
  }
  f.stamp = stamp;
  // The bus is the interface name's trailing number (can0, vcan1), at most kMaxBus.
  const std::string ifs = iface;
  size_t digits = ifs.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(ifs[digits - 1]))) --digits;
  if (ifs.size() - digits > 3 || (digits < ifs.size() && std::atoi(ifs.c_str() + digits) > kMaxBus))
    return fail("interface " + ifs + ": expected a bus number 0–" + std::to_string(kMaxBus));
  f.bus = digits < ifs.size() ? std::atoi(ifs.c_str() + digits) : 0;
  out = f;
  return true;
}

}  // namespace walkex::can
