find_package(benchmark REQUIRED)

add_executable(walkex_bench
  control_bench.cpp
  estimation_bench.cpp
  hqp_bench.cpp
  model_bench.cpp
  plan_bench.cpp
  render_bench.cpp
  twin_bench.cpp
)
target_link_libraries(walkex_bench PRIVATE walkex::model walkex::control walkex::terrain walkex::twin walkex::render walkex::plan benchmark::benchmark_main)
target_include_directories(walkex_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
