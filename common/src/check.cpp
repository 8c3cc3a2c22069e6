#include "walkex/common/check.hpp"

namespace walkex::detail {

void throwPrecondition(const char* function, const char* condition, const std::string& detail) {
  throw PreconditionError(std::string(function) + ": precondition " + condition + " failed" +
                          (detail.empty() ? "" : ": " + detail));
}

void throwSizeMismatch(const char* function, const char* what, long long got,
                       const char* expected_what, long long expected) {
  throw PreconditionError(std::string(function) + ": " + what + " is " + std::to_string(got) +
                          ", expected " + expected_what + " = " + std::to_string(expected));
}

}  // namespace walkex::detail
