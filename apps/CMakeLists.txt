add_executable(rocklab
  main.cpp
  app_context.cpp
  calibrate_command.cpp
  dem_command.cpp
  dic_command.cpp
  experiment_command.cpp
  shpb_command.cpp
)
target_link_libraries(rocklab PRIVATE rocklab_core rocklab_shpb rocklab_dic rocklab_dem rocklab_calibrate_dem rocklab_experiment CLI11::CLI11 fmt::fmt)
rocklab_warnings(rocklab)
