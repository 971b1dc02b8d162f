# Instruction set: x86-64-v3 (AVX2 and FMA, every x86-64 CPU since 2013-2015) when the build
# machine runs it, so the DIC and DEM inner loops vectorise four doubles wide; otherwise the
# baseline. ROCKLAB_ARCH overrides it (e.g. "native", or "" for the compiler's default).
# The DEM library alone (its pair laws run on SIMD lanes, dem/simd.hpp) builds for x86-64-v4
# (AVX-512, eight doubles) where the machine runs that: ROCKLAB_DEM_ARCH, empty for ROCKLAB_ARCH.
# (Not everything: GCC 12 reports false -Wuninitialized warnings from its AVX-512 intrinsics
# inlined through Eigen, PR 105593, and nothing else measured faster with it.)
include(CheckCXXSourceRuns)
# Sets `result` to `level` when a probe built with -march=`level` runs here and finds every CPU
# feature of the list `features`, else to "".
function(rocklab_probe_arch level features result)
  set(test "1")
  foreach(f IN LISTS features)
    string(APPEND test " && __builtin_cpu_supports(\"${f}\")")
  endforeach()
  string(MAKE_C_IDENTIFIER "ROCKLAB_HAS_${level}" var)
  string(TOUPPER "${var}" var)
  set(CMAKE_REQUIRED_FLAGS "-march=${level}")
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return ${test} ? 0 : 1; }" ${var})
  if(${var})
    set(${result} "${level}" PARENT_SCOPE)
  else()
    set(${result} "" PARENT_SCOPE)
  endif()
endfunction()

if(NOT DEFINED ROCKLAB_ARCH)
  set(_arch "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    rocklab_probe_arch(x86-64-v3 "avx2;fma" _arch)
  endif()
  set(ROCKLAB_ARCH "${_arch}" CACHE STRING "-march= for all targets; empty: the compiler's default")
endif()
if(NOT DEFINED ROCKLAB_DEM_ARCH)
  set(_dem_arch "")
  if(ROCKLAB_ARCH STREQUAL "x86-64-v3")
    rocklab_probe_arch(x86-64-v4 "avx512f;avx512vl;avx512bw;avx512dq;avx512cd" _dem_arch)
  endif()
  set(ROCKLAB_DEM_ARCH "${_dem_arch}" CACHE STRING "-march= for the DEM library; empty: ROCKLAB_ARCH")
endif()
if(ROCKLAB_ARCH)
  add_compile_options(-march=${ROCKLAB_ARCH})
endif()
message(STATUS "rocklab: -march=${ROCKLAB_ARCH}, DEM library: -march=${ROCKLAB_DEM_ARCH}")
