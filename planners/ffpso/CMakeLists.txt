# FFPSO baseline (Parker, Butterworth, Luo 2019) as a pure algorithm core.
add_library(e2coop_core_ffpso
  src/ffpso.cpp
)
target_include_directories(e2coop_core_ffpso PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(e2coop_core_ffpso PUBLIC e2coop_core e2coop_planner_common
  PRIVATE e2coop_warnings)
