add_library(rocklab_dic
  bspline.cpp
  cine.cpp
  codecs.cpp
  tiff.cpp
  config.cpp
  crack.cpp
  median_test.cpp
  output.cpp
  icgn.cpp
  image.cpp
  sequence.cpp
  speckle.cpp
  strain.cpp
  synth.cpp
  synth_config.cpp
  tracker.cpp
  propagation.cpp
)
target_link_libraries(rocklab_dic PUBLIC rocklab_core PRIVATE fmt::fmt Eigen3::Eigen opencv_core opencv_imgproc OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_include_directories(rocklab_dic SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(rocklab_dic)

# OpenCV's image and video readers in a module the DIC loads at its first read (dic/codecs.hpp):
# linked into the executable they would load some 220 libraries into every run.
add_library(rocklab_codecs MODULE codecs_module.cpp)
target_include_directories(rocklab_codecs PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(rocklab_codecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rocklab_codecs PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
set_target_properties(rocklab_codecs PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
rocklab_warnings(rocklab_codecs)
add_dependencies(rocklab_dic rocklab_codecs)
include(GNUInstallDirs)
target_compile_definitions(rocklab_dic PRIVATE
  ROCKLAB_CODECS_BUILD_PATH="$<TARGET_FILE:rocklab_codecs>"
  ROCKLAB_CODECS_FROM_BINDIR="../${CMAKE_INSTALL_LIBDIR}/rocklab/$<TARGET_FILE_NAME:rocklab_codecs>")
