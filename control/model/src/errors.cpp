#include "walkex/model/errors.hpp"

namespace walkex::model {

void throwModelError(const std::string& file, int line, const std::string& element,
                     const std::string& what) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": " + element + ": " + what;
  throw ModelError(msg);
}

}  // namespace walkex::model
