# walkex::common: what every library below the harness shares — preconditions that hold in
# Release (check.hpp), the typed-configuration mechanism (config/), SHA-256 of input files.
walkex_library(walkex_common CHECKED
  SOURCES src/check.cpp src/config_field.cpp src/key_list.cpp src/yaml_reader.cpp src/sha256.cpp
  PRIVATE_DEPS yaml-cpp)
add_library(walkex::common ALIAS walkex_common)
