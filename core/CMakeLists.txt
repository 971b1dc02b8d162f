configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)

add_library(rocklab_core
  atomic_file.cpp
  file_lock.cpp
  input_file.cpp
  machine.cpp
  config.cpp
  csv.cpp
  error.cpp
  fft.cpp
  hdf5_io.cpp
  output_folder.cpp
  plot.cpp
  png.cpp
  progress.cpp
  rng.cpp
  suggest.cpp
)
target_include_directories(rocklab_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# toml++ and nlohmann_json appear in config.hpp and output_folder.hpp, so they are public.
target_link_libraries(rocklab_core
  PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt hdf5::hdf5 Eigen3::Eigen OpenMP::OpenMP_CXX opencv_core opencv_imgproc PNG::PNG)
target_include_directories(rocklab_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(rocklab_core)
