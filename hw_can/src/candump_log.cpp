#include "walkex/can/candump_log.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>

namespace walkex::can {

std::string candumpLine(const Frame& f, const std::string& prefix) {
  char head[64];
  std::snprintf(head, sizeof head, "(%.6f) %s%d %0*X#", f.stamp, prefix.c_str(), f.bus,
                f.extended ? 8 : 3, f.id);
  std::string s = head;
  static const char* hex = "0123456789ABCDEF";
  for (int i = 0; i < f.length; ++i) {
    s += hex[f.data[i] >> 4];
    s += hex[f.data[i] & 0xF];
  }
  return s;
}

bool parseCandumpLine(const std::string& line, Frame& out, std::string* error) {
  const auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  double stamp = 0;
  char iface[32];
  char rest[64];
  if (std::sscanf(line.c_str(), "(%lf) %31s %63s", &stamp, iface, rest) != 3)
    return fail("expected '(stamp) iface ID#DATA'");
  const std::string r = rest;
  const auto hash = r.find('#');
  if (hash != 3 && hash != 8) return fail("expected a 3- or 8-digit hex id before '#'");
  char* end = nullptr;
  const std::string id_text = r.substr(0, hash);  // named: `end` points into it
  const unsigned long id = std::strtoul(id_text.c_str(), &end, 16);
  if (*end != '\0') return fail("id is not hex");
  const std::string data = r.substr(hash + 1);
  if (data.size() % 2 != 0 || data.size() > 16) return fail("expected 0–8 data bytes as hex pairs");
  Frame f;
  f.id = static_cast<std::uint32_t>(id);
  f.extended = hash == 8;
  f.length = static_cast<std::uint8_t>(data.size() / 2);
  for (int i = 0; i < f.length; ++i) {
    const std::string byte = data.substr(2 * static_cast<size_t>(i), 2);
    const unsigned long b = std::strtoul(byte.c_str(), &end, 16);
    if (*end != '\0') return fail("data is not hex");
    f.data[i] = static_cast<std::uint8_t>(b);
  }
  f.stamp = stamp;
  const std::string ifs = iface;
  size_t digits = ifs.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(ifs[digits - 1]))) --digits;
  f.bus = digits < ifs.size() ? std::atoi(ifs.c_str() + digits) : 0;
  out = f;
  return true;
}

}  // namespace walkex::can
