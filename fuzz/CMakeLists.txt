# libFuzzer targets for the user-file loaders (scenario with overrides, planner configuration,
# benchmark file with its matrix) and the `--set` arguments. Built only with -DE2COOP_FUZZ=ON and clang;
# scripts/fuzz.sh configures such a build (with the sanitizers and coverage on the whole project
# through CMAKE_CXX_FLAGS, so the framework's code is instrumented too) and runs them.
#
# The root CMakeLists.txt adds this directory under if(E2COOP_FUZZ). It can also be added from a
# wrapper project after the e2coop project (add_subdirectory(<e2coop> e2coop) then
# add_subdirectory(<e2coop>/fuzz fuzz)); scripts/fuzz.sh does that when the root has no E2COOP_FUZZ.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "E2COOP_FUZZ needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} found: "
                  "no fuzz targets. Configure with -DCMAKE_CXX_COMPILER=clang++.")
  return()
endif()

find_package(yaml-cpp REQUIRED)  # already found by the project; harmless again (standalone use)

# The targets themselves always carry the full set; the framework gets -fsanitize=fuzzer-no-link
# (coverage) and the sanitizers from the configuration's CMAKE_CXX_FLAGS.
set(E2COOP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)

foreach(target fuzz_scenario fuzz_planner_config fuzz_bench_spec fuzz_set)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE e2coop_framework e2coop_core_e2coop)
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_compile_options(${target} PRIVATE ${E2COOP_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${E2COOP_FUZZ_FLAGS})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
add_custom_target(fuzz DEPENDS fuzz_scenario fuzz_planner_config fuzz_bench_spec fuzz_set)
