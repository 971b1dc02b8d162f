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
  core/hdf5_io_test.cpp
  core/output_folder_test.cpp
  core/plot_test.cpp
  core/progress_test.cpp
  core/rng_test.cpp
  core/suggest_test.cpp
)
target_link_libraries(core_tests PRIVATE rocklab_core rocklab_test_support GTest::gtest_main
                                         fmt::fmt ${OpenCV_LIBS} OpenMP::OpenMP_CXX)
target_include_directories(core_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(core_tests)
gtest_discover_tests(core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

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
rocklab_cli_test(version 0 "^rocklab [0-9]+\\.[0-9]+\\.[0-9]+" --version)
rocklab_cli_test(help 0 "Exit codes: 0 ok, 2 bad input" --help)
rocklab_cli_test(unknown_option 2 "^rocklab: error: .*--frobnicate" --frobnicate)
rocklab_cli_test(unknown_subcommand 2 "^rocklab: error: " no-such-command)
