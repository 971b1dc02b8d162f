add_library(rocklab_dem
  config.cpp
  engine.cpp
  neighbours.cpp
  packing.cpp
  parallel_bond.cpp
  particles.cpp
  scene.cpp
  vtk.cpp
)
target_link_libraries(rocklab_dem PUBLIC rocklab_core PRIVATE fmt::fmt OpenMP::OpenMP_CXX)
rocklab_warnings(rocklab_dem)
