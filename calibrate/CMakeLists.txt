add_library(rocklab_calibrate
  config.cpp
  overrides.cpp
  problem.cpp
  strategy.cpp
)
target_link_libraries(rocklab_calibrate PUBLIC rocklab_core PRIVATE fmt::fmt NLopt::nlopt OpenMP::OpenMP_CXX)
rocklab_warnings(rocklab_calibrate)
