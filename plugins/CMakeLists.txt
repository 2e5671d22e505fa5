# Thin modules that register planner cores by name. Linked statically into the command for now;
# each module's entry point has the signature a loadable module will export.
add_library(e2coop_planners_module STATIC e2coop_planners/e2coop_planners.cpp)
target_link_libraries(e2coop_planners_module PUBLIC e2coop_core_e2coop PRIVATE e2coop_warnings)

add_library(e2coop_builtin_planners STATIC builtin.cpp)
target_include_directories(e2coop_builtin_planners PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(e2coop_builtin_planners PUBLIC e2coop_planners_module PRIVATE e2coop_warnings)
