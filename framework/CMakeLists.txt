# The host library: scenario, world (FCL), field, energy, simulator, metrics, planner interface and
# registry. Installed as e2coop::framework.
add_library(e2coop_framework SHARED
  src/arc.cpp
  src/bench.cpp
  src/campaign.cpp
  src/energy.cpp
  src/errors.cpp
  src/field.cpp
  src/isolation.cpp
  src/metrics.cpp
  src/ompl/benchmark.cpp
  src/ompl/swarm_planner.cpp
  src/ompl/swarm_space.cpp
  src/params.cpp
  src/perception.cpp
  src/planner_config.cpp
  src/plugin_loader.cpp
  src/registry.cpp
  src/rng.cpp
  src/scenario.cpp
  src/simulator.cpp
  src/types.cpp
  src/world.cpp
  src/yaml_paths.cpp
)
add_library(e2coop::framework ALIAS e2coop_framework)
set_target_properties(e2coop_framework PROPERTIES OUTPUT_NAME e2coop_framework)
target_include_directories(e2coop_framework
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(e2coop_framework
  PUBLIC Eigen3::Eigen e2coop_ompl_deps
  PRIVATE fcl yaml-cpp Boost::headers ${CMAKE_DL_LIBS} e2coop_warnings)
target_compile_definitions(e2coop_framework PRIVATE E2COOP_OMPL_VERSION="${E2COOP_OMPL_VERSION}")
set_target_properties(e2coop_framework PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
