add_library(rocklab_calibrate
  config.cpp
  history.cpp
  overrides.cpp
  problem.cpp
  strategy.cpp
  surrogate.cpp
)
target_link_libraries(rocklab_calibrate PUBLIC rocklab_core PRIVATE fmt::fmt NLopt::nlopt Ceres::ceres Eigen3::Eigen OpenMP::OpenMP_CXX)
rocklab_warnings(rocklab_calibrate)

# The DEM behind the Simulator interface: the only part of calibrate/ that sees dem/ (and shpb/,
# which reads a virtual Split-Hopkinson test's gauges as the lab's).
add_library(rocklab_calibrate_dem dem_simulator.cpp run.cpp)
target_link_libraries(rocklab_calibrate_dem PUBLIC rocklab_calibrate PRIVATE rocklab_dem rocklab_shpb fmt::fmt OpenMP::OpenMP_CXX)
rocklab_warnings(rocklab_calibrate_dem)

# The OpenMPI executor (calibrate/mpi.hpp), when rocklab is built with MPI.
if(ROCKLAB_WITH_MPI)
  target_sources(rocklab_calibrate PRIVATE mpi.cpp)
  target_link_libraries(rocklab_calibrate PUBLIC MPI::MPI_CXX)
  target_compile_definitions(rocklab_calibrate PUBLIC ROCKLAB_WITH_MPI=1)
endif()
