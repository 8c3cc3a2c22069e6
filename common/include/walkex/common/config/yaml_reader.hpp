// Reads a configuration struct (field.hpp) from YAML: every key the struct lists is read into its
// field, a key it does not list is refused, numbers must be finite and in the field's range,
// and each error names the file, the line and the field's path. A map's `<<` merge key (YAML
// 1.1; yaml-cpp 0.7 does not resolve it) is honoured: the merged map's keys, then the map's own.
//
// Heavy (yaml-cpp): include it from the .cpp file that parses one kind of file.
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "walkex/common/config/field.hpp"

namespace walkex::config {

/// 1-based line of `n`, 0 where yaml-cpp has no mark (a missing key).
int lineOf(const YAML::Node& n);
/// What the project reads at most (docs/configuration.md, "Limits"): any file read whole 64 MiB,
/// a YAML document 4 MiB (the shipped ones are below 10 kB), flow collections nested 64 deep.
inline constexpr std::uintmax_t kMaxFileBytes = 64ull << 20;
inline constexpr std::size_t kMaxYamlBytes = 4u << 20;
inline constexpr int kMaxYamlDepth = 64;
inline constexpr const char* kFileLimitDoc = "docs/configuration.md, Limits";
/// The text of the file at `path`; ConfigError "<path>: file: …" when it cannot be opened, is a
/// folder or a device, pipe or socket, or is larger than `max_bytes`.
std::string readFileText(const std::string& path, std::uintmax_t max_bytes = kMaxFileBytes);
/// Why `path` cannot be read as a file although it exists ("is a folder, not a file", "is not a
/// regular file (a device, pipe or socket)"); empty when it is a file or does not exist.
std::string notAFile(const std::string& path);
/// Parses `text`; ConfigError at the offending line for malformed YAML or a non-map document, a
/// key given twice in one map, and for a document over kMaxYamlBytes or nested deeper than
/// kMaxYamlDepth.
YAML::Node loadMap(const std::string& text, const std::string& source);
std::string joinPath(const std::string& path, std::string_view key);

/// What a number field may hold, shared by the numbers inside it (list items, map values).
struct Bounds {
  double lo, hi;
  bool lo_open;
  std::span<const char* const> words;
  template <class T>
  static Bounds of(const Field<T>& f) {
    return {f.lo, f.hi, f.lo_open, f.words};
  }
};

class YamlReader;

template <class T>
concept Configurable = requires(T& t, YamlReader& r) {
  t.serialize(r);
};
template <class T>
concept Validated = requires(const T& t, const Validation& v) {
  t.validate(v);
};
template <class T>
concept FixedVector = requires {
  T::RowsAtCompileTime;
}
&&(T::RowsAtCompileTime > 0);

/// The archive that reads one YAML map into one struct.
class YamlReader {
 public:
  /// `overrides`: the values given over the file's, named in errors instead of a line.
  YamlReader(const std::string& source, YAML::Node map, std::string path,
             const std::vector<Override>* overrides = nullptr);

  template <class T>
  void operator()(Field<T> f) {
    visited_.push_back(f.key);
    const YAML::Node n = lookup(f.key);
    const std::string path = joinPath(path_, f.key);
    if (!n) {
      if (f.automatic) *f.automatic = false;
      // Reported after the unknown keys: a misspelt key is the better message.
      if (f.required && missing_.empty())
        missing_ = {path, "missing (expected " + expectation<T>(Bounds::of(f)) + ")"};
      return;
    }
    if constexpr (std::is_arithmetic_v<T>) {
      if (f.automatic) {
        *f.automatic = n.IsScalar() && n.Scalar() == "auto";
        if (*f.automatic) return;
      }
    }
    read(n, path, *f.value, Bounds::of(f));
  }

  /// Fields of `s` kept in this same map while `active` (the keys one `type:` word allows).
  template <class S>
  void inlined(bool active, const char* /*when*/, S& s) {
    if (active) s.serialize(*this);
  }

  /// Refuses every key of the map that no field visited.
  void refuseUnknownKeys() const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& what) const;
  [[noreturn]] void failAt(int line, const std::string& path, const std::string& what) const;
  /// The line of `key` in this map, or of the map itself.
  int lineOfKey(std::string_view key) const;
  const std::string& path() const { return path_; }

  template <class T>
  void readStruct(const YAML::Node& n, const std::string& path, T& out) const {
    if (!n.IsMap()) fail(n, path, "expected a map");
    YamlReader child(source_, n, path, overrides_);
    if constexpr (requires { requires std::same_as<decltype(out.line), int>; })
      out.line = lineOf(n);
    out.serialize(child);
    child.refuseUnknownKeys();
    if (!child.missing_.empty()) child.fail(n, child.missing_.front(), child.missing_.back());
    if constexpr (Validated<T>) child.validate(out);
  }

 private:
  class StructValidation;
  template <class T>
  void validate(const T& out) const;

  YAML::Node lookup(const char* key) const;

  template <class T>
  static std::string expectation(const Bounds& b) {
    if constexpr (std::same_as<T, bool>) {
      return "true or false";
    } else if constexpr (std::is_enum_v<T>) {
      return "one of " + wordList<T>();
    } else if constexpr (std::same_as<T, std::string>) {
      return b.words.empty() ? "a word" : "one of " + joinWords(b.words);
    } else if constexpr (std::is_arithmetic_v<T>) {
      std::string s = std::is_integral_v<T> ? "a whole number" : "a number";
      return s + rangePhrase(b.lo, b.hi, b.lo_open);
    } else if constexpr (FixedVector<T>) {
      return T::RowsAtCompileTime == 2 ? "[a, b]" : "[x, y, z]";
    } else if constexpr (IsOptional<T>::value) {
      return expectation<typename T::value_type>(b);
    } else if constexpr (IsVector<T>::value && !IsNamedList<T>::value) {
      return "a list";
    } else {
      return "a map";
    }
  }

  static std::string joinWords(std::span<const char* const> words);
  template <class E>
  static std::string wordList() {
    std::string s;
    for (const auto& [value, word] : EnumWords<E>::kWords)
      s += (s.empty() ? "" : ", ") + std::string(word);
    return s;
  }

  double number(const YAML::Node& n, const std::string& path, const Bounds& b, bool whole) const;
  std::string word(const YAML::Node& n, const std::string& path, const Bounds& b) const;
  bool boolean(const YAML::Node& n, const std::string& path) const;

  template <class T>
  void read(const YAML::Node& n, const std::string& path, T& out, const Bounds& b) const {
    if constexpr (std::same_as<T, bool>) {
      out = boolean(n, path);
    } else if constexpr (std::is_enum_v<T>) {
      const Bounds none{b.lo, b.hi, b.lo_open, {}};
      const std::string w = word(n, path, none);
      for (const auto& [value, name] : EnumWords<T>::kWords)
        if (w == name) {
          out = value;
          return;
        }
      fail(n, path, "expected one of " + wordList<T>() + ", got '" + w + "'");
    } else if constexpr (std::same_as<T, std::string>) {
      out = word(n, path, b);
    } else if constexpr (std::is_arithmetic_v<T>) {
      out = static_cast<T>(number(n, path, b, std::is_integral_v<T>));
    } else if constexpr (FixedVector<T>) {
      constexpr int kN = T::RowsAtCompileTime;
      if (!n.IsSequence() || static_cast<int>(n.size()) != kN)
        fail(n, path, "expected " + expectation<T>(b));
      for (int i = 0; i < kN; ++i)
        out[i] = number(n[i], path + "[" + std::to_string(i) + "]", b, false);
    } else if constexpr (IsOptional<T>::value) {
      typename T::value_type v{};
      if constexpr (Configurable<typename T::value_type>) v = out.value_or(v);
      read(n, path, v, b);
      out = std::move(v);
    } else if constexpr (IsNamedList<T>::value || IsMap<T>::value) {
      if (!n.IsMap()) fail(n, path, "expected a map");
      out.clear();
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        if (!b.words.empty()) {
          bool known = false;
          for (const char* w : b.words) known = known || key == w;
          if (!known)
            fail(kv.first, joinPath(path, key),
                 "unknown key (expected one of: " + joinWords(b.words) + ")");
        }
        typename T::value_type::second_type v{};
        read(kv.second, joinPath(path, key), v, Bounds{b.lo, b.hi, b.lo_open, {}});
        if constexpr (requires { requires std::same_as<decltype(v.line), int>; })
          v.line = lineOf(kv.first);  // an entry's line is its key's
        if constexpr (IsMap<T>::value) {
          if (!out.emplace(key, std::move(v)).second)
            fail(kv.first, joinPath(path, key), "listed twice");
        } else {
          for (const auto& [k, unused] : out)
            if (k == key) fail(kv.first, joinPath(path, key), "listed twice");
          out.emplace_back(key, std::move(v));
        }
      }
    } else if constexpr (IsVector<T>::value) {
      if (!n.IsSequence()) fail(n, path, "expected a list");
      out.clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        typename T::value_type v{};
        read(n[i], path + "[" + std::to_string(i) + "]", v, b);
        out.push_back(std::move(v));
      }
    } else {
      static_assert(Configurable<T>,
                    "a field's type must be a number, bool, word, enum, "
                    "fixed vector, optional, list, map or configurable struct");
      // A struct that a bare number may stand for (`limit: 0.3` for `limit: {max: 0.3}`).
      if constexpr (requires(T & t) { t.fromNumber(1.0); }) {
        if (n.IsScalar()) {
          out.fromNumber(number(n, path, b, false));
          return;
        }
      }
      readStruct(n, path, out);
    }
  }

  const std::string& source_;
  const std::vector<Override>* overrides_;
  YAML::Node map_;
  YAML::Node merged_;  ///< the map's `<<` entry, if any
  std::string path_;
  std::vector<const char*> visited_;
  std::vector<std::string> missing_;  ///< {path, message} of the first required key missing
};

class YamlReader::StructValidation final : public Validation {
 public:
  explicit StructValidation(const YamlReader& r) : reader_(r) {}
  [[noreturn]] void fail(std::string_view key, const std::string& what) const override;

 private:
  const YamlReader& reader_;
};

template <class T>
void YamlReader::validate(const T& out) const {
  out.validate(StructValidation(*this));
}

/// Values given on a command line over a file's: `key.path[i].key=value`, the value read as
/// YAML (a number, a word, a list, a map). Applied to the file's tree before it is read, so the
/// reader checks them like the file's own; a key the file does not have is added (and refused
/// like a misspelt one where the struct does not list it).
/// Sets each override in `root` (a map); ConfigError naming the override where its path goes
/// through something that is not a map (or a list, for an index) or an index past a list's end.
void applyOverrides(YAML::Node root, const std::vector<Override>& overrides,
                    const std::string& source);

/// The struct T read from YAML text; `source` names the text in errors. Throws ConfigError.
template <Configurable T>
T parseConfig(const std::string& text, const std::string& source,
              const std::vector<Override>& overrides = {}) {
  T out{};
  YAML::Node root = loadMap(text, source);
  applyOverrides(root, overrides, source);
  YamlReader(source, {}, "", &overrides).readStruct(root, "", out);
  return out;
}

}  // namespace walkex::config
