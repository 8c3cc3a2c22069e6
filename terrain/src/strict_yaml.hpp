// Reading YAML strictly: every map's keys are checked against the ones allowed, numbers must be
// finite and in range, and each error names the file, the line and the field's path.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "walkex/terrain/errors.hpp"

namespace walkex::terrain::detail {

class StrictYaml {
 public:
  explicit StrictYaml(std::string source) : source_(std::move(source)) {}

  static int line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path,
                         const std::string& what) const {
    throwSpecError(source_, line(n), path, what);
  }

  void requireMap(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(n, path, "expected a map");
  }

  void allowKeys(const YAML::Node& n, const std::string& path,
                 std::initializer_list<const char*> keys) const {
    requireMap(n, path);
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (const char* k : keys) known |= key == k;
      if (!known) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        fail(kv.first, path.empty() ? key : path + "." + key,
             "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, path, "expected a finite number, got " + n.Scalar());
    return v;
  }

  /// Optional number with a range check; `def` when the key is absent.
  double number(const YAML::Node& parent, const char* key, const std::string& path, double def,
                double lo = -HUGE_VAL, double hi = HUGE_VAL, bool lo_open = false) const {
    const YAML::Node n = parent[key];
    if (!n) return def;
    const std::string p = path.empty() ? key : path + "." + key;
    const double v = number(n, p);
    if (v < lo || v > hi || (lo_open && v == lo)) {
      std::string range = lo_open ? "(" : "[";
      range += std::isinf(lo) ? "-inf" : trim(lo);
      range += ", ";
      range += std::isinf(hi) ? "inf" : trim(hi);
      range += "]";
      fail(n, p, "expected a value in " + range + ", got " + n.Scalar());
    }
    return v;
  }

  Eigen::Vector2d pair(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, path, "expected [a, b]");
    return {number(n[0], path + "[0]"), number(n[1], path + "[1]")};
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a word");
    return n.Scalar();
  }

  const std::string& source() const { return source_; }

 private:
  static std::string trim(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
  }
  std::string source_;
};

}  // namespace walkex::terrain::detail
