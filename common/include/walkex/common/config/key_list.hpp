// The keys a configuration struct takes, walked from the same field list the reader uses: key
// path, value type, unit, range, default and what it means. `walkex config-keys` prints them,
// so the documentation of a file's keys cannot drift from what its reader accepts.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "walkex/common/config/field.hpp"

namespace walkex::config {

struct KeyInfo {
  std::string path;  ///< "base.min_clearance_m", "features[].height", "joints.<name>.mode"
  std::string type;  ///< "number", "whole number", "true/false", "one of a, b", "[a, b]", …
  std::string unit;
  std::string range;
  std::string default_value;  ///< "" where the key is required
  bool required = false;
  std::string doc;
};

class KeyLister {
 public:
  KeyLister(std::vector<KeyInfo>& out, std::string prefix, std::string when = "")
      : out_(out), prefix_(std::move(prefix)), when_(std::move(when)) {}

  template <class T>
  void operator()(Field<T> f) {
    describe(f, *f.value, prefix_ + f.key);
    if (f.automatic) out_.back().type += " or auto";
  }

  template <class S>
  void inlined(bool /*active*/, const char* when, S& s) {
    KeyLister child(out_, prefix_, when);
    s.serialize(child);
  }

 private:
  template <class T>
  static constexpr bool kStruct = requires(T& t, KeyLister& l) {
    t.serialize(l);
  };

  template <class T, class V>
  void describe(const Field<T>& f, V& value, const std::string& path) {
    using U = std::remove_cvref_t<V>;
    if constexpr (kStruct<U>) {
      KeyLister child(out_, path + ".", when_);
      value.serialize(child);
    } else if constexpr (IsOptional<U>::value) {
      if constexpr (kStruct<typename U::value_type>) {
        typename U::value_type inner = value.value_or(typename U::value_type{});
        KeyLister child(out_, path + ".", when_);
        inner.serialize(child);
      } else {
        add(f, path, typeOf<typename U::value_type>(f), value ? text(*value) : "none");
      }
    } else if constexpr (IsVector<U>::value && !IsNamedList<U>::value) {
      if constexpr (kStruct<typename U::value_type>) {
        typename U::value_type inner{};
        KeyLister child(out_, path + "[].", when_);
        inner.serialize(child);
      } else {
        add(f, path, typeOf<U>(f), f.required ? "" : text(value));
      }
    } else if constexpr (IsNamedList<U>::value) {
      if constexpr (kStruct<typename U::value_type::second_type>) {
        typename U::value_type::second_type inner{};
        KeyLister child(out_, path + ".<name>.", when_);
        inner.serialize(child);
      } else {
        add(f, path, typeOf<U>(f), f.required ? "" : text(value));
      }
    } else if constexpr (IsMap<U>::value) {
      if constexpr (kStruct<typename U::mapped_type>) {
        typename U::mapped_type inner{};
        KeyLister child(out_, path + ".<name>.", when_);
        inner.serialize(child);
      } else {
        add(f, path, typeOf<U>(f), f.required ? "" : text(value));
      }
    } else {
      add(f, path, typeOf<U>(f), f.required ? "" : text(value));
    }
  }

  template <class T>
  void add(const Field<T>& f, const std::string& path, std::string type, std::string def) {
    KeyInfo k;
    k.path = path;
    k.type = std::move(type);
    k.unit = f.unit ? f.unit : unitOfKey(f.key);
    k.range = formatRange(f.lo, f.hi, f.lo_open);
    k.required = f.required;
    k.default_value = std::move(def);
    k.doc = f.text;
    if (!when_.empty()) k.doc = "(" + when_ + ") " + k.doc;
    out_.push_back(std::move(k));
  }

  template <class U, class T>
  static std::string typeOf(const Field<T>& f) {
    if constexpr (std::is_same_v<U, bool>) {
      return "true/false";
    } else if constexpr (std::is_enum_v<U>) {
      std::string s = "one of ";
      bool first = true;
      for (const auto& [v, w] : EnumWords<U>::kWords) {
        s += (first ? "" : ", ") + std::string(w);
        first = false;
      }
      return s;
    } else if constexpr (std::is_same_v<U, std::string>) {
      return f.words.empty() ? "word" : "one of " + join(f.words);
    } else if constexpr (std::is_integral_v<U>) {
      return "whole number";
    } else if constexpr (std::is_arithmetic_v<U>) {
      return "number";
    } else if constexpr (requires { U::RowsAtCompileTime; }) {
      return U::RowsAtCompileTime == 2 ? "[a, b]" : "[x, y, z]";
    } else if constexpr (IsMap<U>::value) {
      return "map: " + (f.words.empty() ? std::string("name") : join(f.words)) + " → " +
             typeOf<typename U::mapped_type>(Field<typename U::mapped_type>{});
    } else if constexpr (IsNamedList<U>::value) {
      return "map: name → " + typeOf<typename U::value_type::second_type>(
                                  Field<typename U::value_type::second_type>{});
    } else {
      return "list of " + typeOf<typename U::value_type>(f);
    }
  }

  static std::string join(std::span<const char* const> words);

  template <class U>
  static std::string text(const U& v) {
    if constexpr (std::is_same_v<U, bool>) {
      return v ? "true" : "false";
    } else if constexpr (std::is_enum_v<U>) {
      for (const auto& [value, w] : EnumWords<U>::kWords)
        if (value == v) return w;
      return "";
    } else if constexpr (std::is_same_v<U, std::string>) {
      return v.empty() ? "\"\"" : v;
    } else if constexpr (std::is_arithmetic_v<U>) {
      return formatNumber(static_cast<double>(v));
    } else if constexpr (requires { U::RowsAtCompileTime; }) {
      std::string s = "[";
      for (int i = 0; i < U::RowsAtCompileTime; ++i) s += (i ? ", " : "") + formatNumber(v[i]);
      return s + "]";
    } else if constexpr (IsVector<U>::value || IsMap<U>::value) {
      return v.empty() ? "{}" : "(see the shipped file)";
    } else {
      return "";
    }
  }

  std::vector<KeyInfo>& out_;
  std::string prefix_;
  std::string when_;
};

/// Every key of the configuration struct T, in the order its reader visits them.
template <class T>
std::vector<KeyInfo> listKeys() {
  std::vector<KeyInfo> out;
  T t{};
  KeyLister lister(out, "");
  t.serialize(lister);
  return out;
}

/// The keys as an aligned text table (key, type, unit, range, default, meaning).
std::string formatKeyTable(const std::vector<KeyInfo>& keys);

}  // namespace walkex::config
