# Google Benchmark programs; `./run bench` runs them all and records the tables in docs/bench/.
add_executable(core_bench core_bench.cpp)
target_link_libraries(core_bench PRIVATE rocklab_core benchmark::benchmark fmt::fmt)
rocklab_warnings(core_bench)

add_executable(shpb_bench shpb_bench.cpp)
target_link_libraries(shpb_bench PRIVATE rocklab_shpb benchmark::benchmark fmt::fmt)
target_compile_definitions(shpb_bench PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(shpb_bench)

add_executable(dic_bench dic_bench.cpp)
target_link_libraries(dic_bench PRIVATE rocklab_dic benchmark::benchmark OpenMP::OpenMP_CXX)
rocklab_warnings(dic_bench)

# The DIC trade table (bias, random error, speed over the correlation knobs); a plain program,
# run by scripts/bench.sh into docs/bench/dic_trade.txt.
add_executable(dic_trade dic_trade.cpp)
target_link_libraries(dic_trade PRIVATE rocklab_dic Eigen3::Eigen OpenMP::OpenMP_CXX)
rocklab_warnings(dic_trade)
# The DIC Challenge 2.0 trade: the period at which 90 % of a sinusoid survives against the noise
# floor, per subset radius and shape function; scripts/bench.sh writes docs/bench/dic_resolution.txt.
add_executable(dic_resolution dic_resolution.cpp)
target_link_libraries(dic_resolution PRIVATE rocklab_dic Eigen3::Eigen)
rocklab_warnings(dic_resolution)

add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE rocklab_dem benchmark::benchmark OpenMP::OpenMP_CXX)
rocklab_warnings(dem_bench)

# The DEM trade table (strength and cost over resolution, time step, loading rate, damping,
# one layer against 3-D); a plain program, run by scripts/bench.sh into docs/bench/dem_trade.txt.
add_executable(dem_trade dem_trade.cpp)
target_link_libraries(dem_trade PRIVATE rocklab_dem fmt::fmt OpenMP::OpenMP_CXX)
rocklab_warnings(dem_trade)

add_executable(grain_bench grain_bench.cpp)
target_link_libraries(grain_bench PRIVATE rocklab_dem benchmark::benchmark OpenMP::OpenMP_CXX)
rocklab_warnings(grain_bench)

# The calibration benchmark (staged against plain BOBYQA and CRS2 on a 6-parameter BDT + UCT
# calibration); a plain program, about 10 minutes, its table in docs/calibrate.md.
add_executable(calibrate_bench calibrate_bench.cpp)
target_link_libraries(calibrate_bench PRIVATE rocklab_calibrate_dem)
target_compile_definitions(calibrate_bench PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(calibrate_bench)

add_executable(shpb_scene_bench shpb_scene_bench.cpp)
target_link_libraries(shpb_scene_bench PRIVATE rocklab_dem benchmark::benchmark)
target_compile_definitions(shpb_scene_bench PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(shpb_scene_bench)

# The whole DEM scene (set-up and stepping apart, 1 and 2 threads, 5k and 50k spheres); a plain
# program, run by scripts/bench.sh into docs/bench/dem_scene.txt.
add_executable(dem_scene dem_scene.cpp)
target_link_libraries(dem_scene PRIVATE rocklab_dem OpenMP::OpenMP_CXX)
target_compile_definitions(dem_scene PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(dem_scene)

# The random packing alone from 5,000 to 500,000 spheres (issue 24): a plain program.
add_executable(packing packing.cpp)
target_link_libraries(packing PRIVATE rocklab_dem OpenMP::OpenMP_CXX)
rocklab_warnings(packing)

# A calibration of the random-packed disc with and without its packings reused (issue 24).
add_executable(calibrate_reuse calibrate_reuse.cpp)
target_link_libraries(calibrate_reuse PRIVATE rocklab_calibrate_dem rocklab_calibrate rocklab_dem)
target_compile_definitions(calibrate_reuse PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(calibrate_reuse)
