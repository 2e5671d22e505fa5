# Micro-benchmarks (Google Benchmark); not run as tests.
find_package(benchmark REQUIRED)
add_executable(e2coop_microbench microbench.cpp)
target_compile_definitions(e2coop_microbench PRIVATE E2COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(e2coop_microbench PRIVATE e2coop_e2coop_planner e2coop_core_ffpso e2coop_core_ppso
                      e2coop_framework benchmark::benchmark
                      e2coop_warnings)
