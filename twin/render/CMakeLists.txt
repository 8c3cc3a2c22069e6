# Offscreen rendering of the twin on OSMesa (no X server, no GPU): terrain, machine, paths.
walkex_library(walkex_render
  SOURCES
    src/camera.cpp
    src/image.cpp
    src/renderer.cpp
    src/visuals.cpp
  PUBLIC_DEPS walkex_model walkex_terrain Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::PNG urdfdom::urdfdom_model)
add_library(walkex::render ALIAS walkex_render)
