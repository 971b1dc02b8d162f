add_library(rocklab_shpb
  bridge.cpp
  config.cpp
  dispersion.cpp
  pochhammer_chree.cpp
  pulse.cpp
  record.cpp
  reduce.cpp
  gauge_checks.cpp
  readings.cpp
  report.cpp
  scope.cpp
  static_analysis.cpp
  static_synth.cpp
  virtual_bar.cpp
)
target_link_libraries(rocklab_shpb PUBLIC rocklab_core rocklab_rock PRIVATE fmt::fmt)
rocklab_warnings(rocklab_shpb)
