// Errors in terrain specs: "<file>:<line>: <field>: <what was expected>".
#pragma once

#include <stdexcept>
#include <string>

namespace walkex::terrain {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throwSpecError(const std::string& file, int line, const std::string& field,
                                 const std::string& what);

}  // namespace walkex::terrain
