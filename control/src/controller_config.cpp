#include "walkex/control/controller_config.hpp"

#include <algorithm>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::control {

int ControllerConfig::Priorities::deepest() const {
  return std::max(
      {physics, base_roll_pitch_height, base_yaw_xy, wheel_yaw, wheel_xy, swing, regularization});
}

ControllerConfig parseControllerConfig(const std::string& text, const std::string& src,
                                       const std::vector<config::Override>& overrides) {
  ControllerConfig c = config::parseConfig<ControllerConfig>(text, src, overrides);
  c.source = src;
  return c;
}

ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::vector<config::Override>& overrides) {
  return parseControllerConfig(config::readFileText(path), path, overrides);
}

std::string defaultControllerPath() { return model::assetPath("heap/controller.yaml"); }

}  // namespace walkex::control
