# `cmake --install` puts the libraries, their headers (under include/rocklab, included as
# "core/config.hpp", ...), the rocklab executable and a CMake package in the prefix, so another
# project can `find_package(rocklab)` and link rocklab::shpb, rocklab::dic, rocklab::dem, ...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROCKLAB_EXPORTED core rock shpb dic dem calibrate calibrate_dem experiment)
foreach(name IN LISTS ROCKLAB_EXPORTED)
  set_target_properties(rocklab_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(rocklab::${name} ALIAS rocklab_${name})
  list(APPEND _rocklab_targets rocklab_${name})
endforeach()
target_include_directories(rocklab_core PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rocklab>)

install(TARGETS ${_rocklab_targets} EXPORT rocklabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rocklab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The DIC's image and video readers, loaded at run time (dic/codecs.hpp says where it looks).
install(TARGETS rocklab_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/rocklab)
foreach(dir core rock shpb dic dem calibrate experiment)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rocklab/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rocklab/core)

set(ROCKLAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rocklab)
install(EXPORT rocklabTargets NAMESPACE rocklab:: DESTINATION ${ROCKLAB_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rocklabConfig.cmake.in ${PROJECT_BINARY_DIR}/rocklabConfig.cmake
                              INSTALL_DESTINATION ${ROCKLAB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rocklabConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rocklabConfig.cmake ${PROJECT_BINARY_DIR}/rocklabConfigVersion.cmake DESTINATION ${ROCKLAB_CMAKE_DIR})
