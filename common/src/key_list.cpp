#include "walkex/common/config/key_list.hpp"

#include <algorithm>

namespace walkex::config {
namespace {

// Column widths count code points, not bytes: "≥" and "→" are one column each.
std::size_t columns(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

void pad(std::string& line, const std::string& cell, std::size_t width) {
  line += cell;
  line.append(width - columns(cell) + 2, ' ');
}

}  // namespace

std::string KeyLister::join(std::span<const char* const> words) {
  std::string s;
  for (const char* w : words) s += (s.empty() ? "" : ", ") + std::string(w);
  return s;
}

std::string formatKeyTable(const std::vector<KeyInfo>& keys) {
  std::size_t w_key = 3, w_type = 4, w_unit = 4, w_range = 5, w_def = 7;
  const auto def = [](const KeyInfo& k) {
    return k.required ? std::string("(required)") : k.default_value;
  };
  for (const KeyInfo& k : keys) {
    w_key = std::max(w_key, columns(k.path));
    w_type = std::max(w_type, std::min<std::size_t>(columns(k.type), 40));
    w_unit = std::max(w_unit, columns(k.unit));
    w_range = std::max(w_range, columns(k.range));
    w_def = std::max(w_def, std::min<std::size_t>(columns(def(k)), 24));
  }
  const auto row = [&](const std::string& a, const std::string& b, const std::string& c,
                       const std::string& d, const std::string& e, const std::string& f) {
    std::string line;
    pad(line, a, w_key);
    pad(line, b, std::max(w_type, columns(b)));
    pad(line, c, w_unit);
    pad(line, d, w_range);
    pad(line, e, std::max(w_def, columns(e)));
    line += f;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    return line + "\n";
  };
  std::string out = row("key", "type", "unit", "range", "default", "meaning");
  for (const KeyInfo& k : keys) out += row(k.path, k.type, k.unit, k.range, def(k), k.doc);
  return out;
}

}  // namespace walkex::config
