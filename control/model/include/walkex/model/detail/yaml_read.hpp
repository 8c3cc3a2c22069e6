// Strict YAML reading for the machine description files: every error names the file, line and
// field and says what was expected (ModelError). For the parsers of the machine's files
// (machine.yaml, sensors.yaml, controller.yaml); include it from .cpp files only, and link
// yaml-cpp.
#pragma once

#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "walkex/model/errors.hpp"

namespace walkex::model::yaml {

// A missing key gives an invalid node, which has no mark: line 0 (the message names the field).
inline int lineOf(const YAML::Node& n) { return n && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

inline double readNumber(const YAML::Node& n, const std::string& src, const std::string& element) {
  if (!n) throwModelError(src, 0, element, "missing: expected a number");
  if (!n.IsScalar()) throwModelError(src, lineOf(n), element, "expected a number");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throwModelError(src, lineOf(n), element, "expected a number, got '" + n.Scalar() + "'");
  }
}

/// A finite number in [lo, hi].
inline double readNumberIn(const YAML::Node& n, const std::string& src, const std::string& element,
                           double lo, double hi) {
  const double v = readNumber(n, src, element);
  if (!(v >= lo && v <= hi))
    throwModelError(src, lineOf(n), element,
                    "expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                        "], got " + std::to_string(v));
  return v;
}

inline bool readBool(const YAML::Node& n, const std::string& src, const std::string& element) {
  if (!n) throwModelError(src, 0, element, "missing: expected true or false");
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throwModelError(src, lineOf(n), element,
                  "expected true or false, got '" +
                      (n.IsScalar() ? n.Scalar() : std::string("a map or list")) + "'");
}

/// Throws on a key of map `n` not in `allowed`.
inline void onlyKeys(const YAML::Node& n, const std::string& src, const std::string& element,
                     std::initializer_list<const char*> allowed) {
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    bool ok = false;
    std::string list;
    for (const char* a : allowed) {
      ok = ok || key == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!ok)
      throwModelError(src, lineOf(kv.first), element.empty() ? key : element + "." + key,
                      "unknown key (expected " + list + ")");
  }
}

inline YAML::Node requireMap(const YAML::Node& parent, const char* key, const std::string& src,
                             const std::string& element) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsMap()) throwModelError(src, lineOf(n ? n : parent), element, "expected a map");
  return n;
}

/// The whole file, or ModelError "path: file: cannot be opened for reading".
inline std::string readFileText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwModelError(path, 0, "file", "cannot be opened for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline YAML::Node loadDocument(const std::string& text, const std::string& src) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throwModelError(src, e.mark.line + 1, "YAML", "malformed: " + e.msg);
  }
}

}  // namespace walkex::model::yaml
