set(WALKEX_MODEL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/center_of_mass.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/configuration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/crba.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/data.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/errors.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/jacobians.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/kinematics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/load.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/machine_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/rnea.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/so3.cpp
)

# `walkex_model_checked` is the same code with asserts live and Eigen's malloc guard compiled in,
# for the no-allocation test (Release's NDEBUG would silence the guard).
foreach(variant walkex_model walkex_model_checked)
  add_library(${variant} ${WALKEX_MODEL_SOURCES})
  target_include_directories(${variant} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${variant}
    PUBLIC Eigen3::Eigen
    PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge tinyxml2::tinyxml2 yaml-cpp)
  target_compile_definitions(${variant} PRIVATE WALKEX_ASSETS_DIR="${WALKEX_ASSETS_DIR}")
endforeach()
target_compile_definitions(walkex_model_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(walkex_model_checked PUBLIC -UNDEBUG)
set_target_properties(walkex_model_checked PROPERTIES EXCLUDE_FROM_ALL $<NOT:$<BOOL:${WALKEX_BUILD_TESTS}>>)
add_library(walkex::model ALIAS walkex_model)
