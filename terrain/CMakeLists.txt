walkex_library(walkex_terrain
  SOURCES
    src/export.cpp
    src/features.cpp
    src/generate.cpp
    src/height_field.cpp
    src/noise.cpp
    src/soil.cpp
    src/terrain_spec.cpp
  PUBLIC_DEPS walkex_common Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp PkgConfig::PNG)
add_library(walkex::terrain ALIAS walkex_terrain)
