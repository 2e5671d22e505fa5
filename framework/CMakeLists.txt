# The core library: plain types, arcs, the environment field, energy, parameters, random numbers,
# errors, the feasibility criterion (feasibility.hpp), the planner interface (local_planner.hpp) and the static-world query
# (static_world_query.hpp). Eigen and the standard library only: planner cores link this and nothing
# else of the framework, so no FCL, yaml-cpp, Boost.DLL or OMPL reaches them. Installed as
# e2coop::core.
add_library(e2coop_core SHARED
  src/arc.cpp
  src/energy.cpp
  src/errors.cpp
  src/feasibility.cpp
  src/field.cpp
  src/params.cpp
  src/rng.cpp
  src/types.cpp
  src/vector_math.cpp
  src/vector_path.cpp
)
add_library(e2coop::core ALIAS e2coop_core)
# The batched field kernel (EnvironmentField::valuesAndDepths, field.cpp), the thrust solves'
# lanes (EnergyModel::inducedVelocitiesOfFlow, energy.cpp) and the batched exp (vector_math.cpp)
# are compiled once per vector path. sqrt without errno and selects without trap semantics let it vectorise (neither changes
# a value: only errno and the floating-point exception flags, which nothing reads), and no FMA
# contraction keeps every path's results the same to the bit whatever -march the build is given
# (tests/test_field.cpp and test_energy.cpp compare every path with the scalar code).
set_source_files_properties(src/field.cpp src/energy.cpp src/vector_math.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
target_include_directories(e2coop_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_core PUBLIC Eigen3::Eigen PRIVATE e2coop_warnings)
set_target_properties(e2coop_core PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# The host library: scenario, world (FCL), simulator, metrics, registry, plugin loader, OMPL adapters,
# on the core library. Installed as e2coop::framework.
add_library(e2coop_framework SHARED
  src/bench.cpp
  src/bench_runner.cpp
  src/campaign.cpp
  src/campaign_runner.cpp
  src/exec/process_pool.cpp
  src/files.cpp
  src/metrics.cpp
  src/ompl/benchmark.cpp
  src/ompl/benchmark_log.cpp
  src/ompl/swarm_planner.cpp
  src/ompl/swarm_space.cpp
  src/perception.cpp
  src/reference_flight.cpp
  src/planner_config.cpp
  src/plugin_loader.cpp
  src/registry.cpp
  src/slurm.cpp
  src/scenario.cpp
  src/scenario_schema.cpp
  src/simulator.cpp
  src/world.cpp
  src/yaml_paths.cpp
)
add_library(e2coop::framework ALIAS e2coop_framework)
set_target_properties(e2coop_framework PROPERTIES OUTPUT_NAME e2coop_framework)
target_include_directories(e2coop_framework
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(e2coop_framework
  PUBLIC e2coop_core Eigen3::Eigen e2coop_ompl_deps
  PRIVATE fcl yaml-cpp Boost::headers ${CMAKE_DL_LIBS} e2coop_warnings)
target_compile_definitions(e2coop_framework PRIVATE E2COOP_OMPL_VERSION="${E2COOP_OMPL_VERSION}"
                                                   E2COOP_FRAMEWORK_VERSION="${PROJECT_VERSION}")
set_target_properties(e2coop_framework PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
