# Installation: libraries, headers, planner modules, the command, data files and the CMake package
# (find_package(e2coop) -> e2coop::framework, and e2coop::core for planner cores that need nothing
# but the plain types, field and planner interface).
include(CMakePackageConfigHelpers)

set(E2COOP_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/e2coop/plugins)
set(E2COOP_INSTALL_BINDIR ${CMAKE_INSTALL_BINDIR})
set(E2COOP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/e2coop)
set(E2COOP_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/e2coop)

# Installed binaries find the framework library relative to themselves.
set_target_properties(e2coop PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# ... and the framework finds the core library next to itself (a user's executable that links
# e2coop::framework alone, with --as-needed, does not list libe2coop_core itself).
set_target_properties(e2coop_framework PROPERTIES INSTALL_RPATH "$ORIGIN")
get_property(e2coop_modules GLOBAL PROPERTY E2COOP_MODULES)
set_target_properties(${e2coop_modules} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")

set_target_properties(e2coop_ompl_deps PROPERTIES EXPORT_NAME ompl)
set_target_properties(e2coop_framework PROPERTIES EXPORT_NAME framework)
set_target_properties(e2coop_core PROPERTIES EXPORT_NAME core)
set_target_properties(e2coop_e2coop_planner PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS e2coop_core e2coop_framework e2coop_ompl_deps e2coop_planner_common e2coop_e2coop_planner
        EXPORT e2coopTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_target_properties(e2coop_planner_common PROPERTIES EXPORT_NAME planner_common)
install(TARGETS e2coop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${e2coop_modules} LIBRARY DESTINATION ${E2COOP_INSTALL_PLUGIN_DIR})
# Each module's manifest next to it: the loader finds modules through their manifests only.
foreach(module ${e2coop_modules})
  install(FILES ${E2COOP_PLUGIN_OUTPUT_DIRECTORY}/${module}.e2coop-plugin
          DESTINATION ${E2COOP_INSTALL_PLUGIN_DIR})
endforeach()
# The manifest writer, for users' own modules (e2coop_add_plugin_manifest in the package).
set_target_properties(e2coop_plugin_manifest PROPERTIES
  EXPORT_NAME plugin_manifest INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS e2coop_plugin_manifest EXPORT e2coopTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES cmake/E2CoopPlugin.cmake DESTINATION ${E2COOP_INSTALL_CMAKEDIR})

install(DIRECTORY framework/include/ planners/common/include/ planners/e2coop/include/
                  plugins/e2coop_planners/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES benchmarks/planners.yaml DESTINATION ${E2COOP_INSTALL_DATA_DIR})
install(DIRECTORY benchmarks/scenarios DESTINATION ${E2COOP_INSTALL_DATA_DIR})

install(EXPORT e2coopTargets NAMESPACE e2coop:: DESTINATION ${E2COOP_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/e2coopConfig.cmake.in
  ${PROJECT_BINARY_DIR}/e2coopConfig.cmake
  INSTALL_DESTINATION ${E2COOP_INSTALL_CMAKEDIR}
  PATH_VARS E2COOP_INSTALL_PLUGIN_DIR E2COOP_INSTALL_BINDIR E2COOP_INSTALL_DATA_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/e2coopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/e2coopConfig.cmake ${PROJECT_BINARY_DIR}/e2coopConfigVersion.cmake
        DESTINATION ${E2COOP_INSTALL_CMAKEDIR})
