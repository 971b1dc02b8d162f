# A dynamic test's bar record and frames on one clock, and the virtual experiment that makes one.
add_library(rocklab_experiment
  config.cpp
  run.cpp
  series.cpp
  synth.cpp
)
target_link_libraries(rocklab_experiment PUBLIC rocklab_core rocklab_dic rocklab_shpb PRIVATE fmt::fmt)
rocklab_warnings(rocklab_experiment)
