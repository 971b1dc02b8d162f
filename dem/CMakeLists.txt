add_library(rocklab_dem
  bars.cpp
  config.cpp
  engine.cpp
  engine_step.cpp
  grains.cpp
  neighbours.cpp
  packing.cpp
  packing_dem.cpp
  packing_cache.cpp
  bond/bond.cpp
  bond/flat_joint.cpp
  bond/parallel_bond.cpp
  bond/registry.cpp
  contact/registry.cpp
  particles.cpp
  plan.cpp
  scene.cpp
  sphere_stiffness.cpp
  shpb_reduction.cpp
  study.cpp
  output.cpp
  study_output.cpp
  vtk.cpp
)
# Ceres for the studies' Weibull fit (dem/study.hpp).
# shpb for the virtual bar's reduction config (dem/shpb_reduction.hpp).
target_link_libraries(rocklab_dem PUBLIC rocklab_core rocklab_rock rocklab_shpb PRIVATE fmt::fmt OpenMP::OpenMP_CXX Ceres::ceres ZLIB::ZLIB)
rocklab_warnings(rocklab_dem)
# The sanitizer build runs at -O1 (a third less build time), but the pair laws' std::experimental::simd
# operators only inline at -O2: at -O1 a DEM run under ASan is some 30 x slower.
if(ROCKLAB_SANITIZE)
  target_compile_options(rocklab_dem PRIVATE -O2)
endif()
if(ROCKLAB_DEM_ARCH)
  # After the global -march (cmake/Arch.cmake), so this one wins.
  target_compile_options(rocklab_dem PRIVATE -march=${ROCKLAB_DEM_ARCH})
endif()
