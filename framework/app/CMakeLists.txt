# The `e2coop` command.
add_executable(e2coop main.cpp cli.cpp run_command.cpp output.cpp viewer.cpp bench_command.cpp
                      campaign_command.cpp slurm_command.cpp)
target_link_libraries(e2coop PRIVATE e2coop_framework e2coop_warnings)
# The command loads its planners as modules; build them with it.
get_property(e2coop_modules GLOBAL PROPERTY E2COOP_MODULES)
add_dependencies(e2coop ${e2coop_modules})
target_compile_definitions(e2coop PRIVATE E2COOP_VERSION="${PROJECT_VERSION}"
                                          E2COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The default planner configuration sits where the command finds it: <prefix>/share/e2coop/.
configure_file(${PROJECT_SOURCE_DIR}/benchmarks/planners.yaml
               ${PROJECT_BINARY_DIR}/share/e2coop/planners.yaml COPYONLY)
