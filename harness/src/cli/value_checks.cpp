#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

#include "commands.hpp"

namespace walkex::harness::cli {
namespace {

/// A value no option takes: empty, or a number that is not finite ("nan", "inf", "1e999") —
/// CLI11's own Range checks compare and so let NaN through.
std::string plainValue(std::string& value) {
  if (value.empty()) return "expected a value, got an empty string";
  const char* begin = value.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end != begin && *end == '\0' && !std::isfinite(v))
    return "expected a finite number, got '" + value + "'";
  return {};
}

/// A seed is a non-negative whole number as written (CLI11 reads "-1" into an unsigned seed as
/// 2^64 − 1).
std::string seedValue(std::string& value) {
  if (value.empty() || value.size() > 20) return "expected a seed: a whole number ≥ 0";
  for (const char c : value)
    if (!std::isdigit(static_cast<unsigned char>(c)))
      return "expected a seed: a whole number ≥ 0, got '" + value + "'";
  return {};
}

}  // namespace

void checkEveryValue(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag
    opt->check(CLI::Validator(plainValue, ""));
    if (opt->check_lname("seed")) opt->check(CLI::Validator(seedValue, "SEED"));
  }
  for (CLI::App* sub : app.get_subcommands({})) checkEveryValue(*sub);
}

}  // namespace walkex::harness::cli
