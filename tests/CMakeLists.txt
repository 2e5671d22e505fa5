find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per component; ctest discovers each TEST.
function(e2coop_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE e2coop_framework e2coop_core_e2coop
                        GTest::gtest GTest::gtest_main yaml-cpp e2coop_warnings)
  get_property(modules GLOBAL PROPERTY E2COOP_MODULES)
  add_dependencies(${name} e2coop ${modules})  # tests load the real modules and run the command
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
  target_compile_definitions(${name} PRIVATE
    E2COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" E2COOP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

e2coop_test(test_arc)
e2coop_test(test_field)
e2coop_test(test_energy)
e2coop_test(test_vector_math)
e2coop_test(test_scenario)
e2coop_test(test_scenario_schema)
e2coop_test(test_world)
e2coop_test(test_pso)
e2coop_test(test_e2coop)
e2coop_test(test_e2coop_safeguard)
e2coop_test(test_closed_loop)
e2coop_test(test_cli)
e2coop_test(test_conformance)
e2coop_test(test_ompl_citizen)
e2coop_test(test_continuous)
e2coop_test(test_three_d)

# Tests of the baseline and replanning cores (their folders' CMakeLists.txt define the libraries).
foreach(t test_baselines test_replanning)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    e2coop_test(${t})
  endif()
endforeach()
if(TARGET e2coop_core_ffpso AND TARGET e2coop_core_ppso AND TARGET test_baselines)
  target_link_libraries(test_baselines PRIVATE e2coop_core_ffpso e2coop_core_ppso)
endif()
if(TARGET e2coop_core_replanning AND TARGET test_replanning)
  target_link_libraries(test_replanning PRIVATE e2coop_core_replanning)
endif()

# Broken modules for the loader tests, kept out of the real plugin directory.
foreach(variant CLASH THROWS OLD_API NO_ENTRY FAULTY_PLANNERS MARKER)
  string(TOLOWER ${variant} lower)
  add_library(fixture_${lower} MODULE plugins/fixtures.cpp)
  target_compile_definitions(fixture_${lower} PRIVATE FIXTURE_${variant})
  target_link_libraries(fixture_${lower} PRIVATE e2coop_framework e2coop_core_e2coop)
  set_target_properties(fixture_${lower} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  list(APPEND fixture_modules fixture_${lower})
endforeach()
# Manifests for the fixtures the loader finds by name (fixture_marker has none: it must never run).
foreach(fixture fixture_clash fixture_old_api fixture_faulty_planners)
  e2coop_add_plugin_manifest(${fixture})
endforeach()
e2coop_test(test_plugins)
add_dependencies(test_plugins ${fixture_modules})
add_dependencies(test_cli ${fixture_modules})
e2coop_test(test_bench)
add_dependencies(test_bench ${fixture_modules})
e2coop_test(test_plugin_manifests)
add_dependencies(test_plugin_manifests ${fixture_modules})

# The installed package as a user meets it: install to a temporary prefix, build both examples
# against it and run them.
add_test(NAME install_and_examples
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_and_examples PROPERTIES TIMEOUT 900)

# The command under hostile probes (issue 15): bad input exits 2 with one line, output failures 1,
# nothing is left half-written, inputs that used to blow up stay within time and memory.
# Issue 17: flight.html and report.html in headless Chromium (scripts/dev.sh installs chromium).
add_test(NAME pages_in_chromium
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/browser/check_pages_in_chromium.sh ${PROJECT_BINARY_DIR})
set_tests_properties(pages_in_chromium PROPERTIES TIMEOUT 600)
add_test(NAME probe_scan COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/probe.sh
                                 ${PROJECT_BINARY_DIR}/bin/e2coop)
set_tests_properties(probe_scan PROPERTIES TIMEOUT 600)

# E2Coop single-robot mode (core and OMPL face).
e2coop_test(test_e2coop_single)
e2coop_test(test_fuzz_regressions)
e2coop_test(test_perception)
e2coop_test(test_campaign)
e2coop_test(test_planner_build ${PROJECT_SOURCE_DIR}/framework/app/output.cpp)
e2coop_test(test_metrics)
e2coop_test(test_exec)
e2coop_test(test_runners)
e2coop_test(test_feasibility)
e2coop_test(test_measurement)
e2coop_test(test_files)
e2coop_test(test_slurm)

# Issue 18: bench and campaign through --slurm on a single-node cluster started for the test
# (scripts/slurm_local.sh; scripts/dev.sh installs slurm and munge), equal to the local runs.
add_test(NAME slurm_cluster
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/check_slurm.sh ${PROJECT_BINARY_DIR})
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
