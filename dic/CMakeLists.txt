add_library(rocklab_dic
  bspline.cpp
  cine.cpp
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
target_link_libraries(rocklab_dic PUBLIC rocklab_core PRIVATE fmt::fmt Eigen3::Eigen ${OpenCV_LIBS} OpenMP::OpenMP_CXX)
target_include_directories(rocklab_dic SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
rocklab_warnings(rocklab_dic)
