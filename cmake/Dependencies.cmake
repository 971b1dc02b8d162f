# Every external dependency of rocklab, found in one place. All come from Debian packages
# (scripts/deps.sh lists and installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Ceres 2 REQUIRED)
find_package(NLopt REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)

if(ROCKLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ROCKLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenMPI is optional: calibrations across machines use it when it is there.
find_package(MPI QUIET COMPONENTS CXX)
if(MPI_CXX_FOUND)
  set(_rocklab_mpi_default ON)
else()
  set(_rocklab_mpi_default OFF)
endif()
option(ROCKLAB_WITH_MPI "Build the OpenMPI executor for calibrations" ${_rocklab_mpi_default})
if(ROCKLAB_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ROCKLAB_WITH_MPI=ON but no MPI C++ library was found (apt-get install libopenmpi-dev)")
endif()

find_program(ROCKLAB_GNUPLOT gnuplot)
if(NOT ROCKLAB_GNUPLOT)
  message(WARNING "gnuplot not found: line plots will fail at run time (apt-get install gnuplot-nox)")
endif()

# The Python package (python/): pybind11 and the interpreter's headers. Off under the sanitizers
# (an instrumented module cannot load into an uninstrumented interpreter).
# Debian's interpreter, which the packages of scripts/deps.sh (numpy, pytest, h5py) serve, unless
# the configure names another (-DPython_EXECUTABLE=...).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG QUIET)
if(Python_FOUND AND pybind11_FOUND AND NOT ROCKLAB_SANITIZE)
  set(_rocklab_python_default ON)
else()
  set(_rocklab_python_default OFF)
endif()
option(ROCKLAB_PYTHON "Build the rocklab Python package" ${_rocklab_python_default})
if(ROCKLAB_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "ROCKLAB_PYTHON=ON but pybind11 was not found (apt-get install pybind11-dev)")
endif()
