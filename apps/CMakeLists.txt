add_executable(rocklab
  main.cpp
  app_context.cpp
)
target_link_libraries(rocklab PRIVATE rocklab_core CLI11::CLI11 fmt::fmt)
rocklab_warnings(rocklab)
