#include <array>
#include <charconv>
#include <cmath>

#include "walkex/common/config/field.hpp"

namespace walkex {
namespace {

std::string describe(const std::string& file, int line, const std::string& field,
                     const std::string& what) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  return msg + ": " + (field.empty() ? "document" : field) + ": " + what;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string field, const std::string& what)
    : std::runtime_error(describe(file, line, field, what)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

namespace config {

std::string unitOfKey(std::string_view key) {
  // Longest suffix first: `_mps2` before `_mps` before `_s`.
  static constexpr std::pair<std::string_view, const char*> kSuffixes[] = {
      {"_mps2", "m/s²"}, {"_per_m", "1/m"}, {"_mps", "m/s"}, {"_dps", "deg/s"}, {"_deg", "deg"},
      {"_rad", "rad"},   {"_hz", "Hz"},     {"_m", "m"},     {"_s", "s"},       {"_N", "N"}};
  for (const auto& [suffix, unit] : kSuffixes)
    if (key.size() > suffix.size() && key.ends_with(suffix)) return unit;
  return "";
}

std::string formatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  // Both forms round-trip; the fixed one reads more easily while it is short ("1000000").
  std::array<char, 400> buf{};
  const auto fixed =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed);
  if (fixed.ec == std::errc() && fixed.ptr - buf.data() <= 8)
    return std::string(buf.data(), fixed.ptr);
  const auto shortest = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), shortest.ptr);
}

std::string formatRange(double lo, double hi, bool lo_open) {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "";
  if (!has_hi) return (lo_open ? "> " : "≥ ") + formatNumber(lo);
  return std::string(lo_open ? "(" : "[") + (has_lo ? formatNumber(lo) : "-inf") + ", " +
         formatNumber(hi) + "]";
}

std::string rangePhrase(double lo, double hi, bool lo_open) {
  const std::string r = formatRange(lo, hi, lo_open);
  if (r.empty()) return "";
  return std::isfinite(hi) ? " in " + r : " " + r;
}

}  // namespace config
}  // namespace walkex
