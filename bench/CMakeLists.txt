find_package(benchmark REQUIRED)

add_executable(walkex_bench
  model_bench.cpp
)
target_link_libraries(walkex_bench PRIVATE walkex::model benchmark::benchmark_main)
