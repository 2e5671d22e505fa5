# OMPL's geometric planners in the closed loop, receding-horizon, with an energy-aware objective.
add_library(e2coop_core_replanning
  src/energy_objective.cpp
  src/replanning.cpp
)
target_include_directories(e2coop_core_replanning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_core_replanning PUBLIC e2coop_framework e2coop_ompl_deps
  PRIVATE e2coop_warnings)
