#include "walkex/model/sensor_config.hpp"

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::model {

SensorConfig parseSensorConfig(const std::string& text, const std::string& src) {
  SensorConfig c = config::parseConfig<SensorConfig>(text, src);
  c.source = src;
  return c;
}

SensorConfig loadSensorConfig(const std::string& path) {
  return parseSensorConfig(config::readFileText(path), path);
}

std::string defaultSensorPath() { return assetPath("heap/sensors.yaml"); }

}  // namespace walkex::model
