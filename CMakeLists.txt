cmake_minimum_required(VERSION 3.25)
project(rocklab VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Rock-fracture lab data reduction and heterogeneous bonded-particle DEM")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ROCKLAB_WERROR "Treat compiler warnings as errors" OFF)
option(ROCKLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROCKLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ROCKLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Position-independent code, so that the libraries link into the Python module as well; without
# semantic interposition the compiler inlines across them as it would in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Arch.cmake)

if(ROCKLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(rock)
add_subdirectory(shpb)
add_subdirectory(dic)
add_subdirectory(dem)
add_subdirectory(calibrate)
add_subdirectory(experiment)
add_subdirectory(apps)
if(ROCKLAB_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/Install.cmake)

if(ROCKLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
