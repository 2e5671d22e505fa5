cmake_minimum_required(VERSION 3.16)
project(e2coop VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(E2COOP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(E2COOP_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(E2COOP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(E2COOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(E2COOP_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Planner modules land where the loader finds them from the executables: <prefix>/lib/e2coop/plugins.
set(E2COOP_PLUGIN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/e2coop/plugins)

# Common compile flags for the project's own targets (not for consumers).
add_library(e2coop_warnings INTERFACE)
target_compile_options(e2coop_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(E2COOP_WARNINGS_AS_ERRORS)
  target_compile_options(e2coop_warnings INTERFACE -Werror)
endif()
if(E2COOP_SANITIZE)
  # GCC 12's instrumentation makes -Wmaybe-uninitialized fire inside libstdc++ (std::regex,
  # std::function): false positives, so that one warning is off in sanitizer builds only.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)  # headers only: Boost.DLL
find_package(ompl REQUIRED)

# OMPL's CMake config defines no imported target: wrap it in one of our own. Its paths are the
# build's only: the installed package (e2coop::ompl) takes them from the consumer's own
# find_package(ompl) (cmake/e2coopConfig.cmake.in), so that an application and e2coop use the one
# OMPL the application found, not the paths of the machine e2coop was built on.
add_library(e2coop_ompl_deps INTERFACE)
foreach(dir ${OMPL_INCLUDE_DIRS})
  target_include_directories(e2coop_ompl_deps SYSTEM INTERFACE $<BUILD_INTERFACE:${dir}>)
endforeach()
foreach(lib ${OMPL_LIBRARIES})
  target_link_libraries(e2coop_ompl_deps INTERFACE $<BUILD_INTERFACE:${lib}>)
endforeach()
# GCC and Clang: __FILE__ (in OMPL's message macros, in assert) relative to the source tree, so
# that messages carry no path of the machine the project was built on.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
# OMPL_VERSION is empty in Debian's build of config.h; the version the logs report comes from here.
set(E2COOP_OMPL_VERSION "${OMPL_VERSION}")

# ---------------------------------------------------------------------------
# Project
# ---------------------------------------------------------------------------
add_subdirectory(framework)
add_subdirectory(planners)
add_subdirectory(plugins)
add_subdirectory(framework/app)
if(E2COOP_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)

if(E2COOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(E2COOP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
