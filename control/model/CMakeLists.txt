walkex_library(walkex_model CHECKED
  SOURCES
    src/center_of_mass.cpp
    src/configuration.cpp
    src/crba.cpp
    src/data.cpp
    src/errors.cpp
    src/jacobians.cpp
    src/kinematics.cpp
    src/load.cpp
    src/machine_config.cpp
    src/sensor_config.cpp
    src/model.cpp
    src/rnea.cpp
    src/so3.cpp
  PUBLIC_DEPS walkex_common Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model console_bridge::console_bridge tinyxml2::tinyxml2 yaml-cpp)
add_library(walkex::model ALIAS walkex_model)
