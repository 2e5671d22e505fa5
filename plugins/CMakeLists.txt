# Planner modules: thin shared libraries that register planner cores by name when loaded.
#
# e2coop_add_module(NAME SOURCES... LIBRARIES...) builds lib<NAME>.so into the plugin directory,
# linking the cores statically and the framework dynamically (one registry, one copy of its code),
# and its manifest <NAME>.e2coop-plugin next to it (e2coop_add_plugin_manifest, written by running
# e2coop_plugin_manifest on the built library: the loader finds modules by their manifests and
# opens a library only when one of its types is needed).
include(${PROJECT_SOURCE_DIR}/cmake/E2CoopPlugin.cmake)

add_executable(e2coop_plugin_manifest manifest_tool/main.cpp)
target_link_libraries(e2coop_plugin_manifest PRIVATE e2coop_framework e2coop_warnings)

function(e2coop_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${M_SOURCES})
  target_link_libraries(${name} PRIVATE e2coop_framework ${M_LIBRARIES} e2coop_warnings)
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${E2COOP_PLUGIN_OUTPUT_DIRECTORY})
  e2coop_add_plugin_manifest(${name})
  set_property(GLOBAL APPEND PROPERTY E2COOP_MODULES ${name})
endfunction()

# E2Coop as an OMPL planner a user links like OMPL's own (e2coop::e2coop_planner in the package:
# std::make_shared<e2coop::omplx::E2CoopOmplPlanner>(si)); the module registers it by name.
add_library(e2coop_e2coop_planner SHARED e2coop_planners/e2coop_ompl_planner.cpp
            $<TARGET_OBJECTS:e2coop_core_e2coop_objects>)
target_include_directories(e2coop_e2coop_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/e2coop_planners/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/planners/e2coop/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_e2coop_planner PUBLIC e2coop_framework e2coop_planner_common
  PRIVATE e2coop_warnings)
set_target_properties(e2coop_e2coop_planner PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME e2coop_planner)

e2coop_add_module(e2coop_planners
  SOURCES e2coop_planners/module.cpp e2coop_planners/register.cpp
  LIBRARIES e2coop_e2coop_planner)

foreach(module e2coop_baselines e2coop_ompl)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
