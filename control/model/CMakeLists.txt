add_library(walkex_model
  src/center_of_mass.cpp
  src/configuration.cpp
  src/crba.cpp
  src/data.cpp
  src/errors.cpp
  src/jacobians.cpp
  src/kinematics.cpp
  src/load.cpp
  src/machine_config.cpp
  src/model.cpp
  src/rnea.cpp
  src/so3.cpp
)
add_library(walkex::model ALIAS walkex_model)
target_include_directories(walkex_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walkex_model
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge tinyxml2::tinyxml2 yaml-cpp)
# Eigen's malloc guard is compiled in everywhere (a flag test on the allocation path only), so a
# test can forbid allocation around any call into the library.
target_compile_definitions(walkex_model
  PUBLIC EIGEN_RUNTIME_NO_MALLOC
  PRIVATE WALKEX_ASSETS_DIR="${WALKEX_ASSETS_DIR}")
