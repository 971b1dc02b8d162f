# Instruction set: x86-64-v3 (AVX2 and FMA, every x86-64 CPU since 2013-2015) when the build
# machine runs it, so the DIC and DEM inner loops vectorise four doubles wide; otherwise the
# baseline. ROCKLAB_ARCH overrides it (e.g. "native", or "" for the compiler's default).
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
if(ROCKLAB_ARCH)
  add_compile_options(-march=${ROCKLAB_ARCH})
endif()
message(STATUS "rocklab: -march=${ROCKLAB_ARCH}")
