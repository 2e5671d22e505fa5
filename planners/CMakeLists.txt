# Pure algorithm cores: Eigen, the standard library and the core library (e2coop_core: plain types,
# field, parameters, the planner interface) only; no FCL, yaml-cpp, Boost.DLL or OMPL in their link
# interface (the replanning core links OMPL, privately). Registration lives in plugins/.
add_library(e2coop_planner_common INTERFACE)
target_include_directories(e2coop_planner_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include> $<INSTALL_INTERFACE:include>)

# E2Coop's core, compiled once: into the static e2coop_core_e2coop (tests, benchmarks, fuzzing,
# fixtures) and into the installed shared library with its OMPL face (plugins/CMakeLists.txt).
add_library(e2coop_core_e2coop_objects OBJECT
  e2coop/src/e2coop.cpp
  e2coop/src/e2coop_adjustment.cpp
  e2coop/src/e2coop_fitness.cpp
  e2coop/src/e2coop_planner.cpp
  e2coop/src/e2coop_safeguard.cpp
  e2coop/src/e2coop_single.cpp
  e2coop/src/e2coop_vertical.cpp
)
target_include_directories(e2coop_core_e2coop_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/e2coop/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_core_e2coop_objects PUBLIC e2coop_core e2coop_planner_common
  PRIVATE e2coop_warnings)
add_library(e2coop_core_e2coop STATIC $<TARGET_OBJECTS:e2coop_core_e2coop_objects>)
target_include_directories(e2coop_core_e2coop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/e2coop/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_core_e2coop PUBLIC e2coop_core e2coop_planner_common)

# Baseline and replanning cores, each in its own folder with its own CMakeLists.txt.
foreach(core ffpso ppso replanning)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${core}/CMakeLists.txt)
    add_subdirectory(${core})
  endif()
endforeach()
