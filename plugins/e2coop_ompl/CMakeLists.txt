e2coop_add_module(e2coop_ompl
  SOURCES module.cpp
  LIBRARIES e2coop_core_replanning)
