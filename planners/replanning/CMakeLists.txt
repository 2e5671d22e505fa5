# OMPL's geometric planners in the closed loop, receding-horizon, with an energy-aware objective.
add_library(e2coop_core_replanning
  src/energy_objective.cpp
  src/replanning.cpp
)
target_include_directories(e2coop_core_replanning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OMPL is private: replanning.hpp needs no OMPL header (energy_objective.hpp, the objective's own
# header for tests, does: its users bring OMPL's include directories).
target_link_libraries(e2coop_core_replanning PUBLIC e2coop_core
  PRIVATE e2coop_ompl_deps e2coop_warnings)
