# One test executable per module; each test file covers one source file of that module.
add_library(rocklab_test_support INTERFACE)
target_include_directories(rocklab_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rocklab_test_support INTERFACE
  ROCKLAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

add_executable(core_tests
  core/atomic_file_test.cpp
  core/config_test.cpp
  core/csv_test.cpp
  core/error_test.cpp
  core/fft_test.cpp
  core/hdf5_io_test.cpp
  core/output_folder_test.cpp
  core/file_lock_test.cpp
  core/input_file_test.cpp
  core/machine_test.cpp
  core/plot_test.cpp
  core/png_test.cpp
  core/progress_test.cpp
  core/rng_test.cpp
  core/suggest_test.cpp
)
target_link_libraries(core_tests PRIVATE rocklab_core rocklab_test_support GTest::gtest_main
                                         fmt::fmt ${OpenCV_LIBS} OpenMP::OpenMP_CXX)
target_include_directories(core_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(core_tests)
gtest_discover_tests(core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(shpb_tests
  shpb/bridge_test.cpp
  shpb/config_test.cpp
  shpb/dispersion_test.cpp
  shpb/pochhammer_chree_test.cpp
  shpb/pulse_test.cpp
  shpb/record_test.cpp
  shpb/reduce_test.cpp
  shpb/reduce_bars_test.cpp
  shpb/scope_test.cpp
  shpb/static_analysis_test.cpp
)
target_link_libraries(shpb_tests PRIVATE rocklab_shpb rocklab_test_support GTest::gtest_main fmt::fmt)
rocklab_warnings(shpb_tests)
gtest_discover_tests(shpb_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# h5py opens what core writes (skipped when Debian's python3-h5py is absent).
add_executable(h5_sample_writer core/h5_sample_writer.cpp)
target_link_libraries(h5_sample_writer PRIVATE rocklab_core)
rocklab_warnings(h5_sample_writer)
add_test(NAME core.h5py_reads_rocklab_files
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core/h5py_check.sh $<TARGET_FILE:h5_sample_writer>
                 ${CMAKE_CURRENT_SOURCE_DIR}/core/h5py_check.py
                 ${CMAKE_CURRENT_BINARY_DIR}/h5py_sample.h5)
set_tests_properties(core.h5py_reads_rocklab_files PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The command line: exit codes and messages.
function(rocklab_cli_test name expected_code regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCODE=${expected_code}
                   "-DREGEX=${regex}" "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS unit)
endfunction()
# Issue 18: each numbered case of lost inputs, runs that cannot finish, shared folders and messages.
add_test(NAME cli.reliability
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/reliability.sh $<TARGET_FILE:rocklab> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/reliability)
set_tests_properties(cli.reliability PROPERTIES LABELS regression)
rocklab_cli_test(version 0 "^rocklab [0-9]+\\.[0-9]+\\.[0-9]+" --version)
add_test(NAME cli.no_codecs_linked
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/linked_libraries.cmake)
set_tests_properties(cli.no_codecs_linked PROPERTIES LABELS unit)
rocklab_cli_test(help 0 "Exit codes: 0 ok, 2 bad input" --help)
rocklab_cli_test(unknown_option 2 "^rocklab: error: .*--frobnicate" --frobnicate)
rocklab_cli_test(unknown_subcommand 2 "^rocklab: error: " no-such-command)
rocklab_cli_test(negative_threads 2 "^rocklab: error: --threads: Value -1 not in range 0 to 4096" --threads -1 dem run x.toml --out y)

# Virtual SHPB tests through the command line, against their truth (data_synthetic/shpb).
foreach(case cylinder disc shaped scope)
  add_test(NAME shpb.cli.round_trip.${case}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/shpb/${case}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DNAME=${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/shpb_round_trip.cmake)
  set_tests_properties(shpb.cli.round_trip.${case} PROPERTIES LABELS regression)
endforeach()
rocklab_cli_test(shpb_missing_config 2 "rocklab: error: .*no-such.toml: cannot open config file"
                 shpb reduce no-such.toml --out /tmp/rocklab-never-written)

# docs/shpb.md holds the key tables that the schemas print: they cannot drift apart.
foreach(kind shpb synth-shpb)
  add_test(NAME docs.config_keys.${kind}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=${kind}
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/shpb.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
  set_tests_properties(docs.config_keys.${kind} PROPERTIES LABELS unit)
endforeach()

# Static tests through the command line against their truth (data_synthetic/static). The crack
# initiation threshold finds a quadratic departure late by design (docs/static.md): 10 %.
add_test(NAME static.cli.round_trip.uct
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/static/uct
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DNAME=uct
                 "-DKEYS=ucs_Pa;0.001;youngs_modulus_Pa;0.01;poisson_ratio;0.02;crack_damage_stress_Pa;0.02;crack_initiation_stress_Pa;0.1"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/static_round_trip.cmake)
add_test(NAME static.cli.round_trip.bdt
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/static/bdt
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DNAME=bdt
                 "-DKEYS=tensile_strength_Pa;0.001;tensile_modulus_Pa;0.01;tensile_poisson_ratio;0.01"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/static_round_trip.cmake)
set_tests_properties(static.cli.round_trip.uct static.cli.round_trip.bdt PROPERTIES LABELS regression)
add_test(NAME docs.config_keys.static
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=static
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/static.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
set_tests_properties(docs.config_keys.static PROPERTIES LABELS unit)

add_executable(dic_tests
  dic/bspline_test.cpp
  dic/codecs_test.cpp
  dic/crack_test.cpp
  dic/icgn_test.cpp
  dic/speckle_test.cpp
  dic/fields_test.cpp
  dic/sequence_file_test.cpp
  dic/tracker_test.cpp
)
target_link_libraries(dic_tests PRIVATE rocklab_dic rocklab_test_support GTest::gtest_main fmt::fmt ${OpenCV_LIBS})
target_include_directories(dic_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(dic_tests)
gtest_discover_tests(dic_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
foreach(kind dic synth-speckle)
  add_test(NAME docs.config_keys.${kind}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=${kind}
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/dic.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
  set_tests_properties(docs.config_keys.${kind} PROPERTIES LABELS unit)
endforeach()

# DIC through the command line: synth speckle, track, and the strain against the truth.
add_test(NAME dic.cli.round_trip.strain
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dic/strain
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dic_round_trip.cmake)
set_tests_properties(dic.cli.round_trip.strain PROPERTIES LABELS regression)
add_test(NAME dic.cli.round_trip.disc_crack
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dic/disc
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dic_crack_round_trip.cmake)
set_tests_properties(dic.cli.round_trip.disc_crack PROPERTIES LABELS regression)

# The experiment pipeline on the committed virtual experiments (data_synthetic/experiment).
foreach(case disc cylinder)
  add_test(NAME experiment.cli.round_trip.${case}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/experiment/${case}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DNAME=${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/experiment_round_trip.cmake)
  set_tests_properties(experiment.cli.round_trip.${case} PROPERTIES LABELS regression)
endforeach()
foreach(kind experiment synth-experiment)
  add_test(NAME docs.config_keys.${kind}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=${kind}
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/experiment.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
  set_tests_properties(docs.config_keys.${kind} PROPERTIES LABELS unit)
endforeach()
rocklab_cli_test(experiment_missing_key 2 "experiment.toml.*trigger_offset"
                 --quiet experiment ${CMAKE_CURRENT_SOURCE_DIR}/apps/data/experiment.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/exp_bad)

# The virtual Split-Hopkinson scenes through the command line: the cylinder's reduced peak
# within 4 % of its true one (it reads 2.9-3.4 % above the faces' mean at time.safety_factor
# 0.3-0.8: the reduction's, not the step's); the disc (equilibrium 0.97 at its peak) runs and
# reduces.
foreach(case uct bdt)
  set(tolerance "")
  if(case STREQUAL "uct")
    set(tolerance 0.04)
  endif()
  add_test(NAME dem.cli.shpb_round_trip.${case}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dem/shpb_${case}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -DNAME=${case} -DTOLERANCE=${tolerance}
                   -DGOLDENS=${CMAKE_CURRENT_SOURCE_DIR}/apps/data/dem_goldens.json
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_shpb_round_trip.cmake)
  set_tests_properties(dem.cli.shpb_round_trip.${case} PROPERTIES LABELS regression)
endforeach()
rocklab_cli_test(dem_shpb_gauge_too_close 2 "incident_gauge = 0.2 m is closer to the specimen than the striker is long"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/shpb_gauge_too_close.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/shpb_bad)
rocklab_cli_test(dem_shpb_platen_speed 2 "a platen speed in a shpb scene"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/shpb_platen_speed.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/shpb_bad2)

# Across modules: the DEM's virtual Split-Hopkinson bar reduced by shpb/ (issue 9).
add_executable(integration_tests
  integration/virtual_shpb_test.cpp
)
target_link_libraries(integration_tests PRIVATE rocklab_dem rocklab_shpb rocklab_core GTest::gtest_main fmt::fmt)
rocklab_warnings(integration_tests)
gtest_discover_tests(integration_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The experiment pipeline as a library (experiment/).
add_executable(experiment_tests
  experiment/experiment_test.cpp
)
target_link_libraries(experiment_tests PRIVATE rocklab_experiment rocklab_test_support GTest::gtest_main fmt::fmt)
target_compile_definitions(experiment_tests PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(experiment_tests)
gtest_discover_tests(experiment_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Issue 18: mutated configs and data files through each subcommand's library path.
add_executable(fuzz_tests
  fuzz/config_round_trip_test.cpp
  fuzz/inputs_fuzz_test.cpp
)
target_link_libraries(fuzz_tests PRIVATE rocklab_calibrate_dem rocklab_experiment rocklab_dic rocklab_dem rocklab_shpb rocklab_core
                                         rocklab_test_support GTest::gtest_main fmt::fmt)
target_compile_definitions(fuzz_tests PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rocklab_warnings(fuzz_tests)
gtest_discover_tests(fuzz_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(calibrate_tests
  calibrate/calibrate_test.cpp
  calibrate/scales_test.cpp
)
target_link_libraries(calibrate_tests PRIVATE rocklab_calibrate_dem GTest::gtest_main fmt::fmt)
# The rocklab executable: the child process of the calibration's isolated DEM runs.
target_compile_definitions(calibrate_tests PRIVATE ROCKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROCKLAB_EXE="$<TARGET_FILE:rocklab>")
add_dependencies(calibrate_tests rocklab)
rocklab_warnings(calibrate_tests)
gtest_discover_tests(calibrate_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(dem_tests
  dem/bars_test.cpp
  dem/bond_test.cpp
  dem/flat_joint_test.cpp
  dem/hertz_mindlin_test.cpp
  dem/packing_test.cpp
  dem/packing_dem_test.cpp
  dem/extremes_test.cpp
  dem/grains_test.cpp
  dem/study_test.cpp
  dem/neighbours_test.cpp
  dem/packing_cache_test.cpp
  dem/plan_test.cpp
  dem/scene_test.cpp
  dem/time_step_test.cpp
)
target_link_libraries(dem_tests PRIVATE rocklab_dem GTest::gtest_main fmt::fmt OpenMP::OpenMP_CXX ZLIB::ZLIB)
rocklab_warnings(dem_tests)
gtest_discover_tests(dem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_test(NAME dem.cli.round_trip.bdt
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dem/bdt -DEXPECT_VALID=ON -DGOLDEN=bdt -DGOLDENS=${CMAKE_CURRENT_SOURCE_DIR}/apps/data/dem_goldens.json
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_round_trip.cmake)
set_tests_properties(dem.cli.round_trip.bdt PROPERTIES LABELS regression)
# The random disc's crack start is chaotic in the last bits of its arithmetic: 0.55 R (invalid,
# warned) in the -O3 AVX2 release build, 0.04 R in the -O1 sanitizer build; either way the
# verdict must follow the start.
add_test(NAME dem.cli.round_trip.bdt_random
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dem/bdt_random -DEXPECT_VALID=ANY -DGOLDEN=bdt_random -DGOLDENS=${CMAKE_CURRENT_SOURCE_DIR}/apps/data/dem_goldens.json
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/random -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_round_trip.cmake)
set_tests_properties(dem.cli.round_trip.bdt_random PROPERTIES LABELS regression)
add_test(NAME dem.cli.rock
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dem/rock
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_rock.cmake)
set_tests_properties(dem.cli.rock PROPERTIES LABELS slow TIMEOUT 3600)
rocklab_cli_test(dem_bad_scene 2 "thin_disc.toml:4: specimen.thickness = 0.0005 m is thinner than one particle"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/thin_disc.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_bad)
rocklab_cli_test(dem_two_speeds 2 "hcp packing of equal spheres.*\n.*give one of loading.platen_velocity and loading.strain_rate.*\n.*curved jaws on a cylinder"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/two_speeds.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_two)
rocklab_cli_test(dem_too_dense 2 "specimen.porosity.*jamming"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/too_dense.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_dense)
add_test(NAME dem.cli.grains_and_study
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/dem/bdt_grains
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/grains -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_grains_round_trip.cmake)
set_tests_properties(dem.cli.grains_and_study PROPERTIES LABELS regression)
add_test(NAME dem.cli.study_moduli
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DSCENE=${PROJECT_SOURCE_DIR}/data_synthetic/calibrate/bench/uct.toml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/dem_study_uct.cmake)
set_tests_properties(dem.cli.study_moduli PROPERTIES LABELS regression)
rocklab_cli_test(dem_bad_weibull 2 "weibull.tensile_strength.shape = 0: must be > 0"
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/bad_grains.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_bad_grains)
rocklab_cli_test(dem_bad_grain_radii 2 "grains.r_min.1. = 0.002 m and grains.r_max.1. = 0.001 m .y."
                 --quiet dem run ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/bad_grain_radii.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_bad_radii)
rocklab_cli_test(dem_no_grains 2 "grains.enabled is false"
                 --quiet dem grains ${CMAKE_CURRENT_SOURCE_DIR}/dem/data/no_grains.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_no_grains)
rocklab_cli_test(dem_study_no_runs 2 "realisations"
                 --quiet dem study ${PROJECT_SOURCE_DIR}/data_synthetic/dem/bdt_grains/scene.toml -n 0 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/dem_study0)
add_test(NAME calibrate.cli.identifiability_and_resume
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/calibrate/bdt
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/calibrate -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/calibrate_round_trip.cmake)
set_tests_properties(calibrate.cli.identifiability_and_resume PROPERTIES LABELS regression)
if(ROCKLAB_WITH_MPI)
  add_test(NAME calibrate.cli.mpi_equals_threads
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DCASE=${PROJECT_SOURCE_DIR}/data_synthetic/calibrate/bdt -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/calibrate_mpi.cmake)
  # CI runs as root, which OpenMPI refuses unless told.
  set_tests_properties(calibrate.cli.mpi_equals_threads PROPERTIES LABELS regression
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
rocklab_cli_test(calibrate_bad_key 2 "unknown key 'cement_facter' in .grains.; did you mean 'cement_factor'"
                 --quiet calibrate ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/data/bad_key.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/cal_bad)
rocklab_cli_test(calibrate_not_a_folder 2 "not a calibration folder"
                 --quiet calibrate --resume ${CMAKE_CURRENT_SOURCE_DIR}/calibrate)
add_test(NAME docs.config_keys.calibrate
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=calibrate
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/calibrate.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
set_tests_properties(docs.config_keys.calibrate PROPERTIES LABELS unit)
add_test(NAME docs.config_keys.dem
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rocklab> -DKIND=dem
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/dem.md -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/docs_keys.cmake)
set_tests_properties(docs.config_keys.dem PROPERTIES LABELS unit)

# The installed package used by a project outside the tree (cmake/Install.cmake); not in the
# sanitizer build, whose libraries only link into sanitized programs.
if(NOT ROCKLAB_SANITIZE)
  add_test(NAME install.consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.cmake)
  set_tests_properties(install.consumer PROPERTIES LABELS regression)
endif()

# The style: every C++ file follows .clang-format (scripts/check_format.sh names the ones that do not).
find_program(ROCKLAB_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${ROCKLAB_CLANG_FORMAT})
set_tests_properties(style.clang_format PROPERTIES LABELS unit)

# The Python package: pytest on tests/python with the build's package and CLI side by side
# (skipped, exit 77, when pytest is not installed).
if(ROCKLAB_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                   ROCKLAB_EXE=$<TARGET_FILE:rocklab> PYTHONDONTWRITEBYTECODE=1
                   ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
