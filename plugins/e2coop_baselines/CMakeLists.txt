e2coop_add_module(e2coop_baselines
  SOURCES module.cpp register.cpp
  LIBRARIES e2coop_core_ffpso e2coop_core_ppso)
