add_executable(pendular main.cpp load_config.cpp cmd_collide.cpp cmd_check.cpp cmd_models.cpp cmd_sweep.cpp
  cmd_analyze.cpp cmd_fit.cpp cmd_synth_tracks.cpp cmd_run.cpp)
target_link_libraries(pendular PRIVATE pendular_core CLI11::CLI11 pendular_warnings)
