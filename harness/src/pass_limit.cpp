#include "walkex/harness/pass_limit.hpp"

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace walkex::harness {

void applyPassLimits(const std::map<std::string, PassLimit>& pass, const nlohmann::json& metrics,
                     nlohmann::json& failures, nlohmann::json& unchecked) {
  for (const auto& [key, limit] : pass) {
    if (!metrics.contains(key)) {
      unchecked.push_back(key);
      continue;
    }
    const nlohmann::json& m = metrics[key];
    const double v = m.is_boolean() ? (m.get<bool>() ? 1.0 : 0.0) : m.get<double>();
    // Written so that a non-finite value fails both.
    if (limit.max && !(v <= *limit.max))
      failures.push_back(key + " = " + std::to_string(v) + " > " + std::to_string(*limit.max));
    if (limit.min && !(v >= *limit.min))
      failures.push_back(key + " = " + std::to_string(v) + " < " + std::to_string(*limit.min));
  }
}

namespace {

void collectNonFinite(const nlohmann::json& value, const std::string& path, nlohmann::json& out) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    out.push_back("metric " + path + " is not finite");
  } else if (value.is_object()) {
    for (const auto& [key, v] : value.items())
      collectNonFinite(v, path.empty() ? key : path + "." + key, out);
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i)
      collectNonFinite(value[i], path + "[" + std::to_string(i) + "]", out);
  }
}

}  // namespace

void failNonFiniteMetrics(const nlohmann::json& metrics, nlohmann::json& failures) {
  collectNonFinite(metrics, "", failures);
}

}  // namespace walkex::harness
