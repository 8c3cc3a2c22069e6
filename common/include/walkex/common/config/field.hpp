// Typed configuration: each configuration struct lists its fields once, in a member template
//
//   template <class Archive> void serialize(Archive& a) {
//     a(WALKEX_FIELD(min_clearance_m).in(0.0, 10.0).doc("base kept this high over the wheels"));
//     a(WALKEX_FIELD(roll_pitch));  // a nested struct with a serialize of its own
//   }
//
// and every archive walks that list: the YAML reader (yaml_reader.hpp: unknown keys refused,
// ranges checked, errors "file:line: field.path: expected …, got …"), the key lister behind
// `walkex config-keys` (key_list.hpp) and the effective-configuration writer (json_writer.hpp).
// The field's name is its YAML key, unit suffix included (`_m`, `_s`, `_deg`, …). Checks that
// involve several fields go in an optional `void validate(config::Validation&) const`. A struct
// with an `int line` member learns the line of its map (for errors found later, across files).
//
// This header is light (no YAML, no JSON): configuration structs include it in public headers.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace walkex {

/// A configuration file that does not say what its reader expects: the message is
/// "<file>:<line>: <field.path>: <what was expected, and what it got>" (":<line>" left out where
/// the line is not known).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string field, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

namespace config {

/// An enum's YAML words: specialise for each enum a configuration file names,
///   template <> struct EnumWords<Mode> { static constexpr std::pair<Mode, const char*> kWords[] =
///     {{Mode::kTorque, "torque"}, {Mode::kVelocity, "velocity"}}; };
template <class E>
struct EnumWords;

/// One field of a configuration struct: its key, where its value lives, and what it may hold.
/// Numbers (also the numbers inside lists, pairs and maps of the field) must be finite and in
/// [lo, hi] ((lo, hi] with `above`); `whole` asks for an integer value.
template <class T>
struct Field {
  const char* key;
  T* value;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool required = true;
  const char* unit = nullptr;  ///< nullptr: from the key's suffix
  const char* text = "";
  std::span<const char* const> words{};  ///< a string field's or a map's allowed words
  bool* automatic = nullptr;             ///< a number field that may say `auto` instead

  Field& in(double lower, double upper) {
    lo = lower;
    hi = upper;
    return *this;
  }
  /// (lower, upper]: strictly above `lower`.
  Field& above(double lower, double upper = std::numeric_limits<double>::infinity()) {
    in(lower, upper);
    lo_open = true;
    return *this;
  }
  /// Absent from the file: the struct's default stays (config-keys prints it).
  Field& optional() {
    required = false;
    return *this;
  }
  Field& units(const char* u) {
    unit = u;
    return *this;
  }
  Field& doc(const char* d) {
    text = d;
    return *this;
  }
  /// A number that may be given as the word `auto` (`duration_s: auto`): `flag` says which.
  Field& orAuto(bool& flag) {
    automatic = &flag;
    return *this;
  }
  /// A word from a fixed list (a string field), or the keys a map may have.
  Field& oneOf(std::span<const char* const> allowed) {
    words = allowed;
    return *this;
  }
};

template <class T>
Field<T> field(const char* key, T& value) {
  return Field<T>{key, &value};
}

/// Cross-field checks of a struct (its `validate`): `fail` names the key relative to the struct
/// and throws ConfigError with that key's line.
class Validation {
 public:
  virtual ~Validation() = default;
  [[noreturn]] virtual void fail(std::string_view key, const std::string& what) const = 0;
  void require(bool condition, std::string_view key, const std::string& what) const {
    if (!condition) fail(key, what);
  }
};

// The container kinds a field may be (shared by the archives).
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsNamedList : std::false_type {};  ///< a map read in the file's order
template <class T>
struct IsNamedList<std::vector<std::pair<std::string, T>>> : std::true_type {};
template <class T>
struct IsMap : std::false_type {};
template <class T>
struct IsMap<std::map<std::string, T>> : std::true_type {};

/// A value given on a command line over a file's: `key.path[i].key` = `value` (read as YAML).
/// yaml_reader.hpp's parseConfig applies them to the file's tree before reading it.
struct Override {
  std::string path, value;
  std::string given;           ///< as the user wrote it ("terrain.resolution=0.05"), for errors
  std::string from = "--set";  ///< where it was given, for errors (a file's map of them)
};
/// "key.path=value" → {path, value}; ConfigError naming `what` when it has no '=' or no path.
Override parseOverride(const std::string& assignment, const std::string& what);

/// The unit a key's suffix names ("m" for `clearance_m`, "deg/s" for `rate_dps`), "" if none.
std::string unitOfKey(std::string_view key);
/// The shortest text that reads back as `v` ("0.05", "1e-09", "inf").
std::string formatNumber(double v);
/// "[lo, hi]", "(lo, hi]", "≥ lo", "" for an unbounded field.
std::string formatRange(double lo, double hi, bool lo_open);
/// What follows "a number" in a message: " in [lo, hi]", " > lo", "" for an unbounded field.
std::string rangePhrase(double lo, double hi, bool lo_open);

}  // namespace config
}  // namespace walkex

/// The field of the enclosing struct's member `member`, its key the member's name.
#define WALKEX_FIELD(member) ::walkex::config::field(#member, member)
