# A planner module written outside the e2coop tree, against the installed package. Drop the built
# libexample_planners.so and its manifest example_planners.e2coop-plugin (written next to it by
# e2coop_add_plugin_manifest) into a directory on E2COOP_PLUGIN_PATH and `e2coop run` offers its
# planner.
cmake_minimum_required(VERSION 3.16)
project(custom_planner_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(e2coop REQUIRED)
add_library(example_planners MODULE evade.cpp)
target_link_libraries(example_planners PRIVATE e2coop::framework)
e2coop_add_plugin_manifest(example_planners)
