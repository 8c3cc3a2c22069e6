cmake_minimum_required(VERSION 3.25)
project(walkex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WALKEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WALKEX_BUILD_BENCH "Build the Google Benchmark binary" ON)

# Every build, Release included, is warning-free: -Werror unless WALKEX_WERROR is OFF (a newer
# compiler's new warning should not stop a user's build; CI keeps it ON).
option(WALKEX_WERROR "Treat compiler warnings as errors" ON)
# Two warnings are off on purpose: -Wrestrict, which g++ 12 at -O3 raises inside libstdc++'s own
# std::string concatenation (GCC bug 105329, a false positive on `"x" + std::to_string(n)`), and
# -Wmissing-field-initializers, which flags aggregates such as `DriveGoal{x, y, yaw}` whose other
# members have default initializers on purpose.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-restrict -Wno-missing-field-initializers)
if(WALKEX_WERROR)
  add_compile_options(-Werror)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Third-party dependencies, all from Debian 12 (scripts/install-deps installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)          # no version file: do not ask for a version
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet in double precision: the .pc brings -DBT_USE_DOUBLE_PRECISION. Never FindBullet (single).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
# Ipopt 3.11 (MUMPS): the planner's NLP solver and the QP tests' oracle. Its .pc adds -DHAVE_CSTDDEF.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# Offscreen OpenGL (Mesa llvmpipe): libOSMesa exports every gl* symbol; never link -lGL before it.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

set(WALKEX_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
# The binaries find their assets at ../share/walkex/assets (control/model/src/load.cpp): in the
# build tree a link to the sources', under an install prefix a copy.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/walkex)
file(CREATE_LINK ${WALKEX_ASSETS_DIR} ${CMAKE_BINARY_DIR}/share/walkex/assets SYMBOLIC)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(WalkexLibrary)

add_subdirectory(common)
add_subdirectory(control)
add_subdirectory(terrain)
add_subdirectory(twin)
add_subdirectory(hw_can)
add_subdirectory(plan)
add_subdirectory(harness)

include(GNUInstallDirs)
install(TARGETS walkex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/walkex/assets)

if(WALKEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WALKEX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
