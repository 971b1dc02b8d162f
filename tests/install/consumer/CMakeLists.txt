# A project outside rocklab that finds the installed package and links its libraries.
cmake_minimum_required(VERSION 3.25)
project(rocklab_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(rocklab 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rocklab::shpb rocklab::dic rocklab::experiment)
