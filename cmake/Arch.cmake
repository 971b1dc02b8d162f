# Instruction set: x86-64-v3 (AVX2 and FMA, every x86-64 CPU since 2013-2015) when the build
# machine runs it, so the DIC and DEM inner loops vectorise four doubles wide; otherwise the
# baseline. ROCKLAB_ARCH overrides it (e.g. "native", or "" for the compiler's default).
# The DEM library alone (its pair laws run on SIMD lanes, dem/simd.hpp) builds for x86-64-v4
# (AVX-512, eight doubles) where the machine runs that: ROCKLAB_DEM_ARCH, empty for ROCKLAB_ARCH.
# (Not everything: GCC 12 reports false -Wuninitialized warnings from its AVX-512 intrinsics
# inlined through Eigen, PR 105593, and nothing else measured faster with it.)
include(CheckCXXSourceRuns)
if(NOT DEFINED ROCKLAB_ARCH)
  set(_arch "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs("
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1;
      }" ROCKLAB_HAS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(ROCKLAB_HAS_X86_64_V3)
      set(_arch "x86-64-v3")
    endif()
  endif()
  set(ROCKLAB_ARCH "${_arch}" CACHE STRING "-march= for all targets; empty: the compiler's default")
endif()
if(NOT DEFINED ROCKLAB_DEM_ARCH)
  set(_dem_arch "")
  if(ROCKLAB_ARCH STREQUAL "x86-64-v3")
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v4")
    check_cxx_source_runs("
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512vl\") &&
               __builtin_cpu_supports(\"avx512bw\") && __builtin_cpu_supports(\"avx512dq\") &&
               __builtin_cpu_supports(\"avx512cd\") ? 0 : 1;
      }" ROCKLAB_HAS_X86_64_V4)
    unset(CMAKE_REQUIRED_FLAGS)
    if(ROCKLAB_HAS_X86_64_V4)
      set(_dem_arch "x86-64-v4")
    endif()
  endif()
  set(ROCKLAB_DEM_ARCH "${_dem_arch}" CACHE STRING "-march= for the DEM library; empty: ROCKLAB_ARCH")
endif()
if(ROCKLAB_ARCH)
  add_compile_options(-march=${ROCKLAB_ARCH})
endif()
message(STATUS "rocklab: -march=${ROCKLAB_ARCH}, DEM library: -march=${ROCKLAB_DEM_ARCH}")
