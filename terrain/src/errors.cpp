#include "walkex/terrain/errors.hpp"

namespace walkex::terrain {

void throwSpecError(const std::string& file, int line, const std::string& field,
                    const std::string& what) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  throw SpecError(msg + ": " + field + ": " + what);
}

}  // namespace walkex::terrain
