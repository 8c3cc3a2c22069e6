// Errors raised while loading the machine description (URDF, machine.yaml).
//
// Every message names the file, the line where it is known, the element, and what was expected,
// so that the CLI can print it on one line and a user can fix the file without reading code.
#pragma once

#include <stdexcept>
#include <string>

namespace walkex::model {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "<file>:<line>: <element>: <what>" (": <line>" omitted when line <= 0).
[[noreturn]] void throwModelError(const std::string& file, int line, const std::string& element,
                                  const std::string& what);

}  // namespace walkex::model
