// Preconditions that hold in every build: checks at the public entry points of the libraries
// (a wrong-sized q, one task row more than the solver was sized for) that throw, naming the
// function and the offending values, where an assert would vanish under NDEBUG and let the call
// write out of bounds. The failing branch is out of line and cold; the check itself is one
// comparison, cheap enough for a controller tick's entry points. Inner loops keep assert.
//
//   WALKEX_THROW_UNLESS(levels_ < max_levels_, "levels: " + std::to_string(max_levels_));
//   WALKEX_CHECK_SIZE(q.size(), model.nq());
//     → "forwardKinematics: q.size() is 5, expected model.nq() = 30"
#pragma once

#include <stdexcept>
#include <string>

namespace walkex {

/// A public function called in a way its contract rules out.
class PreconditionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
[[noreturn, gnu::cold]] void throwPrecondition(const char* function, const char* condition,
                                               const std::string& detail);
[[noreturn, gnu::cold]] void throwSizeMismatch(const char* function, const char* what,
                                               long long got, const char* expected_what,
                                               long long expected);
}  // namespace detail
}  // namespace walkex

/// Throws walkex::PreconditionError unless `condition`; `message` (a std::string expression) is
/// evaluated only then.
#define WALKEX_THROW_UNLESS(condition, message)                             \
  do {                                                                      \
    if (!(condition)) [[unlikely]]                                          \
      ::walkex::detail::throwPrecondition(__func__, #condition, (message)); \
  } while (false)

/// Throws walkex::PreconditionError unless the two sizes are equal, naming both expressions.
#define WALKEX_CHECK_SIZE(got, expected)                                          \
  do {                                                                            \
    const long long walkex_got_ = static_cast<long long>(got);                    \
    const long long walkex_expected_ = static_cast<long long>(expected);          \
    if (walkex_got_ != walkex_expected_) [[unlikely]]                             \
      ::walkex::detail::throwSizeMismatch(__func__, #got, walkex_got_, #expected, \
                                          walkex_expected_);                      \
  } while (false)
