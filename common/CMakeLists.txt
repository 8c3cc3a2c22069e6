# walkex::common: what every library below the harness shares — preconditions that hold in
# Release (check.hpp).
walkex_library(walkex_common CHECKED SOURCES src/check.cpp)
add_library(walkex::common ALIAS walkex_common)
