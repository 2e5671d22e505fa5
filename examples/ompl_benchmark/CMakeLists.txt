# An OMPL benchmark program, like OMPL's own benchmark demos, built against the installed package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<e2coop prefix> && cmake --build build
#   build/ompl_benchmark OUT_DIR [RUNS] [SECONDS]
#   ompl_benchmark_statistics OUT_DIR/*.log -d OUT_DIR/results.db -p OUT_DIR/results.pdf
cmake_minimum_required(VERSION 3.16)
project(ompl_benchmark LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ompl REQUIRED)
find_package(e2coop REQUIRED)
add_executable(ompl_benchmark main.cpp)
target_link_libraries(ompl_benchmark PRIVATE e2coop::e2coop_planner)  # E2Coop, as OMPL links RRTstar
