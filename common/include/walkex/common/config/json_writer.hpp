// The effective configuration as JSON: every field of a configuration struct after its defaults,
// walked from the same field list the reader uses (field.hpp). A run writes it into run.json so
// that a result can be traced to the values that made it. Include from .cpp files (nlohmann).
#pragma once

#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "walkex/common/config/field.hpp"

namespace walkex::config {

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& out) : out_(out) { out_ = nlohmann::json::object(); }

  template <class T>
  void operator()(Field<T> f) {
    out_[f.key] = f.automatic && *f.automatic ? nlohmann::json("auto") : toJson(*f.value);
  }

  template <class S>
  void inlined(bool active, const char* /*when*/, S& s) {
    if (active) s.serialize(*this);
  }

  template <class U>
  static nlohmann::json toJson(U& v) {
    if constexpr (requires(U & t, JsonWriter & w) { t.serialize(w); }) {
      nlohmann::json j;
      JsonWriter w(j);
      v.serialize(w);
      return j;
    } else if constexpr (std::is_enum_v<U>) {
      for (const auto& [value, word] : EnumWords<U>::kWords)
        if (value == v) return word;
      return nullptr;
    } else if constexpr (std::is_arithmetic_v<U> || std::is_same_v<U, std::string>) {
      return v;
    } else if constexpr (requires { U::RowsAtCompileTime; }) {
      nlohmann::json a = nlohmann::json::array();
      for (int i = 0; i < U::RowsAtCompileTime; ++i) a.push_back(v[i]);
      return a;
    } else if constexpr (IsOptional<U>::value) {
      return v ? toJson(*v) : nlohmann::json(nullptr);
    } else if constexpr (IsMap<U>::value || IsNamedList<U>::value) {
      nlohmann::json j = nlohmann::json::object();
      for (auto& [key, value] : v) j[key] = toJson(value);
      return j;
    } else {
      nlohmann::json a = nlohmann::json::array();
      for (auto& item : v) a.push_back(toJson(item));
      return a;
    }
  }

 private:
  nlohmann::json& out_;
};

/// Every field of `config` (a copy is walked: serialize takes its members by reference).
template <class T>
nlohmann::json effectiveConfig(T config) {
  return JsonWriter::toJson(config);
}

}  // namespace walkex::config
