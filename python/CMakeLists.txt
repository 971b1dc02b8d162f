# The Python package `rocklab`: the extension module _rocklab (bindings.cpp, pybind11) and the
# package's Python files, laid out in the build tree as BUILD/python/rocklab so that
# PYTHONPATH=BUILD/python imports it, and installed by `cmake --install` into
# ROCKLAB_PYTHON_INSTALL_DIR (default: lib/pythonX.Y/site-packages,
# dist-packages for Debian's interpreter).
# NO_EXTRAS: no link-time optimisation (the libraries are built without it) and no strip.
pybind11_add_module(_rocklab MODULE NO_EXTRAS bindings.cpp calibrate_bindings.cpp convert.cpp
                    dic_bindings.cpp record_bindings.cpp)
target_link_libraries(_rocklab PRIVATE rocklab_calibrate_dem rocklab_calibrate rocklab_dic rocklab_shpb rocklab_dem rocklab_core)
target_include_directories(_rocklab PRIVATE ${PROJECT_SOURCE_DIR})
rocklab_warnings(_rocklab)
set(ROCKLAB_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/rocklab)
set_target_properties(_rocklab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ROCKLAB_PYTHON_PACKAGE})
# The DIC's image and video readers beside the extension (dic/codecs.hpp looks there first).
add_dependencies(_rocklab rocklab_codecs)
add_custom_command(TARGET _rocklab POST_BUILD COMMAND ${CMAKE_COMMAND} -E copy_if_different
                   $<TARGET_FILE:rocklab_codecs> ${ROCKLAB_PYTHON_PACKAGE}/)

file(GLOB ROCKLAB_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rocklab/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/rocklab/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/rocklab/py.typed)
foreach(file IN LISTS ROCKLAB_PYTHON_FILES)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${ROCKLAB_PYTHON_PACKAGE}/${name} COPYONLY)
endforeach()

# lib/pythonX.Y/site-packages, or dist-packages for a Debian interpreter (the folder its
# sys.path holds under /usr/local).
execute_process(COMMAND ${Python_EXECUTABLE} -c
                "import sys; v = sys.version_info; d = 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'; print(f'lib/python{v.major}.{v.minor}/{d}')"
                OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ROCKLAB_PYTHON_INSTALL_DIR ${_platlib} CACHE STRING
    "where `cmake --install` puts the rocklab package, relative to the prefix")
install(TARGETS _rocklab rocklab_codecs LIBRARY DESTINATION ${ROCKLAB_PYTHON_INSTALL_DIR}/rocklab)
install(FILES ${ROCKLAB_PYTHON_FILES} DESTINATION ${ROCKLAB_PYTHON_INSTALL_DIR}/rocklab)
